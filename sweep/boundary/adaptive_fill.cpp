#include "sweep/boundary/adaptive_fill.h"

#include <stdexcept>
#include <utility>

namespace reinit {

AdaptiveFill::AdaptiveFill(const Refinement& r, std::function<bool(size_t)> owns)
    : r_(r), owns_(std::move(owns)), state_(r.cells(), CellState::open), outcome_(r.cells(), CellOutcome::walking) {}

bool AdaptiveFill::covers(size_t cell) const { return !owns_ || r_.in_owned_box(cell, owns_); }

bool AdaptiveFill::owns_cell(size_t cell) const { return !owns_ || owns_(r_.box_of(cell)); }

std::vector<size_t> AdaptiveFill::decide(int level) {
  std::vector<size_t> todo, corners;
  for (size_t cell : r_.cells_at(level)) {
    if (!covers(cell)) continue;
    if (level == 0) {
      todo.push_back(cell);
      continue;
    }
    r_.corners(cell, corners);
    bool agree = true;
    for (size_t c : corners) {
      if (state_[c] == CellState::open) throw std::logic_error("adaptive fill: a corner of a new cell is undecided");
      agree = agree && outcome_[c] == outcome_[corners[0]];
    }
    if (agree) {
      state_[cell] = CellState::filled;
      outcome_[cell] = outcome_[corners[0]];
    } else {
      todo.push_back(cell);
    }
  }
  return todo;
}

void AdaptiveFill::set_run(size_t cell, CellOutcome o) {
  state_[cell] = CellState::run;
  outcome_[cell] = o;
}

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

std::vector<size_t> verify_sample(const AdaptiveFill& fill, size_t cells, double fraction) {
  std::vector<size_t> out;
  const double scale = 18446744073709551616.0;  // 2^64
  for (size_t i = 0; i < cells; ++i)
    if (fill.state(i) == CellState::filled && fill.owns_cell(i) &&
        (fraction >= 1 || static_cast<double>(splitmix64(static_cast<std::uint64_t>(i))) < fraction * scale))
      out.push_back(i);
  return out;
}

}  // namespace reinit
