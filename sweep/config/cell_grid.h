// Cell numbering of a grid: row-major mixed radix over the axes' sizes, the last axis varying
// fastest. A sub-grid numbers the value combinations of some axes only (one snapshot or one
// shared prefix per combination).
#pragma once

#include <cstddef>
#include <vector>

namespace reinit {

struct Grid {
  std::vector<size_t> shape;  // values per axis

  size_t cells() const;
  std::vector<size_t> coords(size_t cell) const;        // per-axis value index of a cell
  size_t index(const std::vector<size_t>& coords) const;  // the cell at these coordinates
};

// the grid over some axes of a full grid
struct SubGrid {
  std::vector<int> axes;  // indices into the full grid's axes
  Grid grid;              // their sizes

  SubGrid() = default;
  SubGrid(const Grid& full, std::vector<int> axes);
  // the combination a cell of the full grid falls in, from its full coordinates
  size_t index_of(const std::vector<size_t>& full_coords) const;
  // this combination's value index on each of `axes`
  std::vector<size_t> coords(size_t k) const { return grid.coords(k); }
};

}  // namespace reinit
