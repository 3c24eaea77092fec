#include "sweep/config/cell_combos.h"

#include <cstring>
#include <map>

namespace reinit {

CellCombos::CellCombos(const SweepConfig& cfg, const std::vector<int>& axes) : cfg_(&cfg), axes_(axes) {
  if (!cfg.sampled) {
    sub_ = SubGrid(cfg.grid(), cfg.dims_of(axes));
    return;
  }
  // by the bits of the values: equal draws (a choice, a group's point) share a combination
  std::map<std::vector<std::uint64_t>, std::uint32_t> seen;
  const size_t n = cfg.cells();
  of_.resize(n);
  std::vector<std::uint64_t> key(axes.size());
  for (size_t i = 0; i < n; ++i) {
    for (size_t a = 0; a < axes.size(); ++a) {
      const double v = cfg.axes[static_cast<size_t>(axes[a])].values[i];
      std::memcpy(&key[a], &v, sizeof v);
    }
    const auto it = seen.emplace(key, static_cast<std::uint32_t>(first_.size())).first;
    if (it->second == first_.size()) first_.push_back(i);
    of_[i] = it->second;
  }
}

size_t CellCombos::of(size_t cell) const {
  if (!first_.empty()) return of_[cell];
  return sub_.index_of(cfg_->coords(cell));
}

size_t CellCombos::first_cell(size_t k) const {
  if (!first_.empty()) return first_[k];
  std::vector<size_t> c(cfg_->dims.size(), 0);
  const std::vector<size_t> sc = sub_.coords(k);
  for (size_t a = 0; a < sub_.axes.size(); ++a) c[static_cast<size_t>(sub_.axes[a])] = sc[a];
  return cfg_->grid().index(c);
}

}  // namespace reinit
