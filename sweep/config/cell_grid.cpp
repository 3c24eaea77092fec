#include "sweep/config/cell_grid.h"

#include <utility>

namespace reinit {

size_t Grid::cells() const {
  size_t n = 1;
  for (size_t s : shape) n *= s;
  return n;
}

std::vector<size_t> Grid::coords(size_t cell) const {
  std::vector<size_t> c(shape.size());
  for (size_t k = shape.size(); k-- > 0;) {
    c[k] = cell % shape[k];
    cell /= shape[k];
  }
  return c;
}

size_t Grid::index(const std::vector<size_t>& coords) const {
  size_t k = 0;
  for (size_t a = 0; a < shape.size(); ++a) k = k * shape[a] + coords[a];
  return k;
}

SubGrid::SubGrid(const Grid& full, std::vector<int> axes_in) : axes(std::move(axes_in)) {
  for (int a : axes) grid.shape.push_back(full.shape[static_cast<size_t>(a)]);
}

size_t SubGrid::index_of(const std::vector<size_t>& full_coords) const {
  std::vector<size_t> c;
  c.reserve(axes.size());
  for (int a : axes) c.push_back(full_coords[static_cast<size_t>(a)]);
  return grid.index(c);
}

}  // namespace reinit
