// The distinct value combinations some axes of a sweep take over its cells (one snapshot per
// combination of the model axes, one shared prefix per combination of the axes acting before
// the push). A grid's are a sub-grid over those axes' dimensions; a sampled sweep's are found
// by value, numbered in the order of the first cell with each.
#pragma once

#include <cstdint>
#include <vector>

#include "sweep/config/grid.h"

namespace reinit {

class CellCombos {
 public:
  CellCombos() = default;
  CellCombos(const SweepConfig& cfg, const std::vector<int>& axes);
  size_t count() const { return first_.empty() ? sub_.grid.cells() : first_.size(); }
  size_t of(size_t cell) const;          // the combination of a cell
  size_t first_cell(size_t k) const;     // the lowest cell with combination k
  const std::vector<int>& axes() const { return axes_; }

 private:
  const SweepConfig* cfg_ = nullptr;
  std::vector<int> axes_;
  SubGrid sub_;                      // a grid's, over the axes' dimensions
  std::vector<std::uint32_t> of_;    // a sample's: per cell
  std::vector<size_t> first_;        // a sample's: per combination
};

}  // namespace reinit
