// The decisions of a boundary-adaptive map, level by level (sweep/config/refinement.h): which cells
// to run, and which to fill from the corners of their face. Results come from the caller, so
// the decisions depend on outcomes only (never on threads, timing, resumption or shards).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "sweep/config/refinement.h"
#include "sweep/store/survival_map.h"

namespace reinit {

enum class CellState : std::uint8_t { open, run, filled };

class AdaptiveFill {
 public:
  // owns(box): the boxes of the initial grid this run covers (a shard's; all by default)
  explicit AdaptiveFill(const Refinement& r, std::function<bool(size_t)> owns = nullptr);

  // the cells of `level` this run covers that must be run; those whose face corners agree are
  // filled with the corners' outcome. Every cell of the levels before must be decided.
  std::vector<size_t> decide(int level);
  void set_run(size_t cell, CellOutcome o);  // the outcome of a cell decide() listed

  CellState state(size_t cell) const { return state_[cell]; }
  CellOutcome outcome(size_t cell) const { return outcome_[cell]; }
  bool covers(size_t cell) const;  // in the closure of an owned box
  bool owns_cell(size_t cell) const;  // its box (Refinement::box_of) is owned: a shard's own cells

 private:
  const Refinement& r_;
  std::function<bool(size_t)> owns_;
  std::vector<CellState> state_;
  std::vector<CellOutcome> outcome_;
};

// a deterministic sample of the filled cells a run owns: cell i with probability `fraction`,
// decided by a hash of i alone (the same cells whatever the shard split)
std::vector<size_t> verify_sample(const AdaptiveFill& fill, size_t cells, double fraction);

}  // namespace reinit
