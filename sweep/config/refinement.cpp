#include "sweep/config/refinement.h"

#include <algorithm>

namespace reinit {

namespace {

// the levels needed to halve an interval of len grid steps down to steps of one
int depth(size_t len) { return len < 2 ? 0 : 1 + depth(len - len / 2); }

}  // namespace

Refinement::Refinement(std::vector<size_t> shape, std::vector<size_t> initial)
    : grid_{std::move(shape)}, initial_(std::move(initial)) {
  for (size_t k = 0; k < grid_.shape.size(); ++k) {
    ratio_.push_back(initial_[k] < 2 ? 1 : (grid_.shape[k] - 1) / (initial_[k] - 1));
    levels_ = std::max(levels_, depth(ratio_[k]));
  }
}

Refinement::Birth Refinement::born(size_t axis, size_t value) const {
  const size_t r = ratio_[axis], q = value % r, base = value - q;
  if (q == 0) return {};
  size_t lo = 0, hi = r;  // bisect the box's interval down to the value
  for (int level = 1;; ++level) {
    const size_t mid = lo + (hi - lo) / 2;
    if (q == mid) return {level, base + lo, base + hi};
    (q < mid ? hi : lo) = mid;
  }
}

int Refinement::level_of(size_t cell) const {
  const std::vector<size_t> c = coords(cell);
  int level = 0;
  for (size_t k = 0; k < c.size(); ++k) level = std::max(level, born(k, c[k]).level);
  return level;
}

std::vector<size_t> Refinement::cells_at(int level) const {
  // the values of each axis present at this level; the product, keeping the cells new at it
  std::vector<std::vector<size_t>> present(grid_.shape.size());
  for (size_t k = 0; k < grid_.shape.size(); ++k)
    for (size_t i = 0; i < grid_.shape[k]; ++i)
      if (born(k, i).level <= level) present[k].push_back(i);
  std::vector<size_t> out, at(grid_.shape.size(), 0), c(grid_.shape.size());
  for (;;) {
    int newest = 0;
    for (size_t k = 0; k < c.size(); ++k) {
      c[k] = present[k][at[k]];
      newest = std::max(newest, born(k, c[k]).level);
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
  std::vector<Birth> birth;
  for (size_t k = 0; k < c.size(); ++k)
    if (const Birth b = born(k, c[k]); b.level == level) spanning.push_back(k), birth.push_back(b);
  out.clear();
  std::vector<size_t> corner = c;
  for (size_t bits = 0; bits < (size_t{1} << spanning.size()); ++bits) {
    for (size_t s = 0; s < spanning.size(); ++s) corner[spanning[s]] = (bits >> s) & 1 ? birth[s].hi : birth[s].lo;
    out.push_back(index(corner));
  }
}

size_t Refinement::boxes() const {
  size_t n = 1;
  for (size_t k = 0; k < initial_.size(); ++k) n *= boxes_on(k);
  return n;
}

size_t Refinement::box_of(size_t cell) const {
  const std::vector<size_t> c = coords(cell);
  size_t box = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    const size_t per = boxes_on(k);
    box = box * per + std::min(c[k] / ratio_[k], per - 1);
  }
  return box;
}

namespace {

using BoxRange = std::pair<size_t, size_t>;  // the boxes, first to last, one axis's value lies in

// whether any box of the product of per-axis ranges is owned (box numbers row-major, per[k]
// boxes on axis k)
bool any_owned(const std::vector<BoxRange>& range, const std::vector<size_t>& per,
               const std::function<bool(size_t)>& owns) {
  std::vector<size_t> at(range.size());
  for (size_t k = 0; k < range.size(); ++k) at[k] = range[k].first;
  for (;;) {
    size_t box = 0;
    for (size_t k = 0; k < range.size(); ++k) box = box * per[k] + at[k];
    if (owns(box)) return true;
    size_t k = range.size();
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

}  // namespace

bool Refinement::in_owned_box(size_t cell, const std::function<bool(size_t)>& owns) const {
  const std::vector<size_t> c = coords(cell);
  // per axis the one or two boxes whose closure holds the value
  std::vector<BoxRange> range(c.size());
  std::vector<size_t> per(c.size());
  for (size_t k = 0; k < c.size(); ++k) {
    per[k] = boxes_on(k);
    if (initial_[k] < 2) continue;
    const size_t last = initial_[k] - 2, b = c[k] / ratio_[k];
    range[k] = {c[k] % ratio_[k] == 0 && b > 0 ? b - 1 : b, std::min(b, last)};
  }
  return any_owned(range, per, owns);
}

size_t Refinement::count_covered(const std::function<bool(size_t)>& owns, bool level0_only) const {
  // per axis, its values in classes that lie in the same boxes: each breakpoint of the initial
  // grid (one value, in the boxes on either side) and each box's inside (ratio - 1 values)
  struct Class {
    BoxRange boxes;
    size_t values;
  };
  const size_t d = grid_.shape.size();
  std::vector<std::vector<Class>> classes(d);
  std::vector<size_t> per(d);
  for (size_t k = 0; k < d; ++k) {
    per[k] = boxes_on(k);
    if (initial_[k] < 2) {
      classes[k].push_back({{0, 0}, 1});
      continue;
    }
    for (size_t j = 0; j <= per[k]; ++j) {
      classes[k].push_back({{j > 0 ? j - 1 : 0, std::min(j, per[k] - 1)}, 1});
      if (j < per[k] && !level0_only && ratio_[k] > 1) classes[k].push_back({{j, j}, ratio_[k] - 1});
    }
  }
  size_t covered = 0;
  std::vector<size_t> at(d, 0);
  std::vector<BoxRange> range(d);
  for (;;) {
    size_t values = 1;
    for (size_t k = 0; k < d; ++k) values *= classes[k][at[k]].values, range[k] = classes[k][at[k]].boxes;
    if (any_owned(range, per, owns)) covered += values;
    size_t k = d;
    for (;;) {
      if (k == 0) return covered;
      --k;
      if (++at[k] < classes[k].size()) break;
      at[k] = 0;
    }
  }
}

}  // namespace reinit
