#include "sweep/refinement.h"

#include <algorithm>

namespace reinit {

Refinement::Refinement(std::vector<size_t> shape, std::vector<size_t> initial)
    : shape_(std::move(shape)), initial_(std::move(initial)) {
  for (size_t k = 0; k < shape_.size(); ++k) {
    const size_t n = shape_[k];
    ratio_.push_back(initial_[k] < 2 ? 1 : (n - 1) / (initial_[k] - 1));
    born_.emplace_back(n, -1);
    parent_.emplace_back(n, std::make_pair(size_t{0}, size_t{0}));
    std::vector<size_t> points;  // this level's breakpoints, ascending
    for (size_t j = 0; j < initial_[k]; ++j) points.push_back(j * ratio_[k]);
    for (size_t p : points) born_[k][p] = 0;
    for (int level = 1;; ++level) {
      std::vector<size_t> next;
      for (size_t i = 0; i < points.size(); ++i) {
        next.push_back(points[i]);
        if (i + 1 == points.size() || points[i + 1] - points[i] < 2) continue;
        const size_t mid = points[i] + (points[i + 1] - points[i]) / 2;
        born_[k][mid] = level;
        parent_[k][mid] = {points[i], points[i + 1]};
        next.push_back(mid);
      }
      if (next.size() == points.size()) break;
      levels_ = std::max(levels_, level);
      points = std::move(next);
    }
  }
}

size_t Refinement::cells() const {
  size_t n = 1;
  for (size_t s : shape_) n *= s;
  return n;
}

std::vector<size_t> Refinement::coords(size_t cell) const {
  std::vector<size_t> c(shape_.size());
  for (size_t k = shape_.size(); k-- > 0;) {
    c[k] = cell % shape_[k];
    cell /= shape_[k];
  }
  return c;
}

size_t Refinement::index(const std::vector<size_t>& c) const {
  size_t cell = 0;
  for (size_t k = 0; k < shape_.size(); ++k) cell = cell * shape_[k] + c[k];
  return cell;
}

int Refinement::level_of(size_t cell) const {
  const std::vector<size_t> c = coords(cell);
  int level = 0;
  for (size_t k = 0; k < c.size(); ++k) level = std::max(level, born_[k][c[k]]);
  return level;
}

std::vector<size_t> Refinement::cells_at(int level) const {
  // the values of each axis present at this level; the product, keeping the cells new at it
  std::vector<std::vector<size_t>> present(shape_.size());
  for (size_t k = 0; k < shape_.size(); ++k)
    for (size_t i = 0; i < shape_[k]; ++i)
      if (born_[k][i] <= level) present[k].push_back(i);
  std::vector<size_t> out, at(shape_.size(), 0), c(shape_.size());
  for (;;) {
    int newest = 0;
    for (size_t k = 0; k < c.size(); ++k) {
      c[k] = present[k][at[k]];
      newest = std::max(newest, born_[k][c[k]]);
    }
    if (newest == level) out.push_back(index(c));
    size_t k = c.size();
    for (;;) {
      if (k == 0) return out;
      --k;
      if (++at[k] < present[k].size()) break;
      at[k] = 0;
    }
  }
}

void Refinement::corners(size_t cell, std::vector<size_t>& out) const {
  const std::vector<size_t> c = coords(cell);
  const int level = level_of(cell);
  std::vector<size_t> spanning;  // the axes whose value is new at this level
  for (size_t k = 0; k < c.size(); ++k)
    if (born_[k][c[k]] == level) spanning.push_back(k);
  out.clear();
  std::vector<size_t> corner = c;
  for (size_t bits = 0; bits < (size_t{1} << spanning.size()); ++bits) {
    for (size_t s = 0; s < spanning.size(); ++s) {
      const auto& [lo, hi] = parent_[spanning[s]][c[spanning[s]]];
      corner[spanning[s]] = (bits >> s) & 1 ? hi : lo;
    }
    out.push_back(index(corner));
  }
}

size_t Refinement::boxes() const {
  size_t n = 1;
  for (size_t v : initial_) n *= v < 2 ? 1 : v - 1;
  return n;
}

size_t Refinement::box_of(size_t cell) const {
  const std::vector<size_t> c = coords(cell);
  size_t box = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const size_t per = initial_[k] < 2 ? 1 : initial_[k] - 1;
    box = box * per + std::min(c[k] / ratio_[k], per - 1);
  }
  return box;
}

bool Refinement::in_owned_box(size_t cell, const std::function<bool(size_t)>& owns) const {
  const std::vector<size_t> c = coords(cell);
  // per axis the one or two boxes whose closure holds the value; try every combination
  std::vector<std::pair<size_t, size_t>> range(c.size());
  for (size_t k = 0; k < c.size(); ++k) {
    if (initial_[k] < 2) continue;
    const size_t last = initial_[k] - 2, b = c[k] / ratio_[k];
    range[k] = {c[k] % ratio_[k] == 0 && b > 0 ? b - 1 : b, std::min(b, last)};
  }
  std::vector<size_t> at(c.size());
  for (size_t k = 0; k < c.size(); ++k) at[k] = range[k].first;
  for (;;) {
    size_t box = 0;
    for (size_t k = 0; k < c.size(); ++k) box = box * (initial_[k] < 2 ? 1 : initial_[k] - 1) + at[k];
    if (owns(box)) return true;
    size_t k = c.size();
    for (;;) {
      if (k == 0) return false;
      --k;
      if (at[k] < range[k].second) {
        ++at[k];
        break;
      }
      at[k] = range[k].first;
    }
  }
}

}  // namespace reinit
