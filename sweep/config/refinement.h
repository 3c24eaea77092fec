// The levels of a boundary-adaptive map (docs/sweep.md, "Adaptive maps"). Level 0 is the
// initial sub-grid: n_k evenly spaced values of each axis's count_k (count_k - 1 a multiple of
// n_k - 1). Each level halves every interval of the level before that is two or more grid
// steps long (at its integer midpoint), until the full grid is reached. Every level is the
// product of per-axis breakpoint lists, so a cell new at level L is the midpoint of exactly one
// level L-1 face (edge, square, ..., box): its coordinates new at L span their intervals, the
// others stay fixed. The cell is run when the outcomes of that face's corners differ and
// filled with their common outcome when they agree. A face lies in every box that holds it,
// so the decision is the same seen from either side, and the cells inside one box of the
// initial grid depend only on cells inside it: boxes can be split among shards.
// Nothing here is tabulated per axis value: a value's level and the interval it halves follow
// from its place in its box by bisection, so a 10^7-value axis costs no memory.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "sweep/config/cell_grid.h"

namespace reinit {

class Refinement {
 public:
  // shape: the full grid's values per axis; initial: the level-0 values per axis (validated
  // by the caller: 1 <= n <= count, n >= 2 unless count == 1, (count - 1) % (n - 1) == 0)
  Refinement(std::vector<size_t> shape, std::vector<size_t> initial);

  int levels() const { return levels_; }  // the last level: the full grid's resolution
  size_t cells() const { return grid_.cells(); }
  const std::vector<size_t>& shape() const { return grid_.shape; }
  std::vector<size_t> cells_at(int level) const;  // the cells new at this level, ascending
  int level_of(size_t cell) const;
  // the corners of the face a cell of level >= 1 is the midpoint of (2^s cells, s the
  // number of its coordinates new at that level)
  void corners(size_t cell, std::vector<size_t>& out) const;

  // boxes of the initial grid (n_k - 1 per axis, 1 for an axis of one value), row-major
  size_t boxes() const;
  // the box a cell belongs to: the one at or below it on every axis (the last box takes the
  // top end); each cell has exactly one
  size_t box_of(size_t cell) const;
  // whether the cell lies in (the closure of) a box for which owns(box) holds
  bool in_owned_box(size_t cell, const std::function<bool(size_t box)>& owns) const;
  // how many cells lie in the closure of an owned box (all cells, or level 0's only), counted
  // over classes of axis values, not cell by cell: a dry run's count of a shard's cells
  size_t count_covered(const std::function<bool(size_t box)>& owns, bool level0_only) const;

 private:
  struct Birth {
    int level = 0;                 // the level the value first appears at
    size_t lo = 0, hi = 0;         // the interval it halves (level >= 1)
  };
  Birth born(size_t axis, size_t value) const;
  std::vector<size_t> coords(size_t cell) const { return grid_.coords(cell); }
  size_t index(const std::vector<size_t>& c) const { return grid_.index(c); }
  size_t boxes_on(size_t axis) const { return initial_[axis] < 2 ? 1 : initial_[axis] - 1; }
  Grid grid_;  // the full grid's numbering of cells (sweep/config/cell_grid.h)
  std::vector<size_t> initial_, ratio_;
  int levels_ = 0;
};

}  // namespace reinit
