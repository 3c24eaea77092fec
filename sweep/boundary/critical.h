// Critical values along one axis (`reinit critical`, docs/critical.md): for every grid point of
// the other axes, where walking ends along the critical axis, found by a scan and bisection
// instead of a grid. The search runs on a lattice of the axis at the tolerance: the lattice is
// an ordinary sweep (SweepConfig) whose critical axis has intervals + 1 values, so each value
// tried is a cell of that sweep, run, journalled and replayed as sweeps do.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sweep/config/grid.h"
#include "sweep/store/survival_map.h"

namespace reinit {

struct CriticalSpec {
  size_t axis = 0;       // index of the critical axis among the lattice's axes
  double start = 0, stop = 0, tolerance = 0;  // search interval and tolerance [axis unit]
  size_t intervals = 1;  // lattice values start + k (stop - start) / intervals, k = 0..intervals
  int probes = 7;        // evenly spaced interior values tried before bisecting [1]
  bool bands = false;    // report every walking interval, not only the first boundary
};

struct CriticalConfig {
  SweepConfig lattice;  // the sweep of every lattice value at every point
  CriticalSpec spec;
  Json echo;            // the critical config as parsed (lattice echo + the search settings)
  std::string hash;     // of echo

  size_t points() const { return lattice.cells() / (spec.intervals + 1); }
  // the lattice cell of a point at lattice index k (points in row-major order of the other axes)
  size_t cell(size_t point, size_t k) const;
  std::vector<size_t> point_axes() const;  // indices of the other axes, in order
};

// parse: a sweep config with exactly one axis marked "critical": true, given by linspace
// {start, stop}, "tolerance" [its unit], optional "probes" and "bands"; ConfigError names the field
CriticalConfig critical_from_json(const Json& j);
// its parts, for a dry run that makes no lattice whole: the lattice's sweep document (the
// critical axis as its linspace) with the search settings, and the checks of the lattice
// (cells: the whole lattice's, counted from the axes' sizes)
Json critical_lattice_doc(const Json& j, CriticalSpec& spec);
void check_lattice(const SweepConfig& lattice, const CriticalSpec& spec, size_t cells);

enum class PointStatus {
  boundary,        // walking from start up to `survived`, not at `fell`
  all_walk,        // every value tried walks: no boundary in the interval
  fails_at_start,  // the interval's start does not walk: no walking interval begins there
  bands,           // bands mode: the walking intervals in `bands` (maybe none)
};
const char* point_status_name(PointStatus s);

struct Band {
  long from = -1, to = -1;  // lattice indices of its lowest and highest walking values
  long below = -1, above = -1;  // the non-walking values just outside (-1: the interval's end)
  CellOutcome outcome_below = CellOutcome::walking, outcome_above = CellOutcome::walking;
};

struct CriticalPoint {
  bool done = false;
  PointStatus status = PointStatus::boundary;
  long survived = -1, fell = -1;              // lattice indices (-1: none)
  CellOutcome outcome = CellOutcome::walking;  // the class at fell
  std::vector<long> islands;                  // walking scan values above fell
  std::vector<Band> bands;
  int runs = 0;        // distinct values tried [1]
  int probe_runs = 0;  // of which interior scan values [1]
  int undecided_runs = 0;  // of the runs, those that ended undecided [1]
};

// the lattice indices of the scan: both ends and `probes` evenly spaced values between
std::vector<long> scan_indices(const CriticalSpec& s);

// one point's search; at(k) gives the outcome at lattice index k (called once per index)
CriticalPoint search_point(const CriticalSpec& s, const std::function<CellOutcome(long)>& at);

}  // namespace reinit
