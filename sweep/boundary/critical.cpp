#include "sweep/boundary/critical.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/engine/report.h"

namespace reinit {

namespace {

constexpr size_t kMaxIntervals = 100000;     // tolerance down to 1e-5 of the interval
constexpr size_t kMaxLatticeCells = 10000000;  // about 50 bytes of memory each

bool is_critical(const Json& a) { return a.is_object() && a.contains("critical"); }

// the critical axis's own fields, read and checked; returns the axis as a plain linspace axis
Json read_critical_axis(const Json& a, const std::string& where, CriticalSpec& s) {
  for (auto it = a.begin(); it != a.end(); ++it) {
    const std::string& k = it.key();
    if (k != "name" && k != "path" && k != "critical" && k != "linspace" && k != "tolerance" && k != "probes" &&
        k != "bands" && k.rfind('_', 0) != 0)
      throw ConfigError(where + "." + k, k == "values" ? "the critical axis is searched over an interval: give linspace {start, stop} and tolerance"
                                                       : "unknown key (a critical axis has name, path, critical, linspace, tolerance, probes, bands)");
  }
  if (!a.contains("linspace") || !a["linspace"].is_object())
    throw ConfigError(where + ".linspace", "expected {start, stop}: the interval searched");
  const Json& l = a["linspace"];
  for (auto it = l.begin(); it != l.end(); ++it)
    if (it.key() == "count")
      throw ConfigError(where + ".linspace.count", "the critical axis's resolution is its tolerance, not a count; give probes for the scan");
    else if (it.key() != "start" && it.key() != "stop")
      throw ConfigError(where + ".linspace." + it.key(), "unknown key");
  for (const char* f : {"start", "stop"})
    if (!l.contains(f) || !l[f].is_number()) throw ConfigError(where + ".linspace." + f, "expected a number");
  s.start = l["start"].get<double>();
  s.stop = l["stop"].get<double>();
  if (!(s.stop > s.start))
    throw ConfigError(where + ".linspace.stop", "value " + format_number(s.stop) + " is not above start " + format_number(s.start));
  if (!a.contains("tolerance") || !a["tolerance"].is_number() || !(a["tolerance"].get<double>() > 0))
    throw ConfigError(where + ".tolerance", "expected a number > 0 [the axis's unit], got " + (a.contains("tolerance") ? a["tolerance"].dump() : "nothing"));
  s.tolerance = a["tolerance"].get<double>();
  const double n = std::ceil((s.stop - s.start) / s.tolerance * (1 - 1e-12));
  if (!(n <= static_cast<double>(kMaxIntervals)))
    throw ConfigError(where + ".tolerance", "value " + format_number(s.tolerance) + " makes more than " + std::to_string(kMaxIntervals) +
                                                " lattice intervals over [" + format_number(s.start) + ", " + format_number(s.stop) + "]");
  s.intervals = std::max<size_t>(1, static_cast<size_t>(n));
  if (a.contains("probes")) {
    const Json& p = a["probes"];
    if (!p.is_number_integer() || p.get<long long>() < 0 || p.get<long long>() > 1000)
      throw ConfigError(where + ".probes", "expected an integer in [0, 1000], got " + p.dump());
    s.probes = p.get<int>();
  }
  if (a.contains("bands")) {
    if (!a["bands"].is_boolean()) throw ConfigError(where + ".bands", "expected true or false, got " + a["bands"].dump());
    s.bands = a["bands"].get<bool>();
  }
  Json plain = {{"path", a.contains("path") ? a["path"] : Json(nullptr)},
                {"linspace", {{"start", s.start}, {"stop", s.stop}, {"count", s.intervals + 1}}}};
  if (a.contains("name")) plain["name"] = a["name"];
  return plain;
}

}  // namespace

const char* point_status_name(PointStatus s) {
  switch (s) {
    case PointStatus::boundary: return "boundary";
    case PointStatus::all_walk: return "all_walk";
    case PointStatus::fails_at_start: return "fails_at_start";
    case PointStatus::bands: return "bands";
  }
  return "?";
}

size_t CriticalConfig::cell(size_t point, size_t k) const {
  size_t cell = 0, stride = 1, rest = point;
  const size_t critical_dim = lattice.axes[spec.axis].dim;
  for (size_t d = lattice.dims.size(); d-- > 0;) {
    const size_t n = lattice.dims[d];
    size_t c = k;
    if (d != critical_dim) c = rest % n, rest /= n;
    cell += c * stride;
    stride *= n;
  }
  return cell;
}

std::vector<size_t> CriticalConfig::point_axes() const {
  std::vector<size_t> out;
  for (size_t a = 0; a < lattice.axes.size(); ++a)
    if (a != spec.axis) out.push_back(a);
  return out;
}

Json critical_lattice_doc(const Json& j, CriticalSpec& spec) {
  if (!j.is_object()) throw ConfigError("(top level)", "expected an object, got " + json_type_name(j));
  if (!j.contains("axes") || !j["axes"].is_array() || j["axes"].empty())
    throw ConfigError("axes", "expected a non-empty array of axes, one of them marked \"critical\": true");
  if (j.contains("sample"))
    throw ConfigError("sample", "reinit critical searches a grid of the other axes; a sampled sweep has none (run it with reinit sweep)");
  Json sweep = j;
  int marked = 0;
  for (size_t k = 0; k < j["axes"].size(); ++k) {
    const Json& a = j["axes"][k];
    const std::string where = "axes[" + std::to_string(k) + "]";
    if (!is_critical(a)) continue;
    if (!a["critical"].is_boolean()) throw ConfigError(where + ".critical", "expected true or false, got " + a["critical"].dump());
    if (!a["critical"].get<bool>()) {
      sweep["axes"][k].erase("critical");
      continue;
    }
    if (marked++) throw ConfigError(where + ".critical", "a second critical axis (one axis is searched, the others are a grid)");
    spec.axis = k;
    sweep["axes"][k] = read_critical_axis(a, where, spec);
  }
  if (!marked) throw ConfigError("axes", "no axis is marked \"critical\": true (the one searched for the boundary)");
  // axis groups (several paths along one dimension of points) only after the critical axis, so
  // that its entry is its axis and its dimension
  for (size_t k = 0; k < spec.axis; ++k)
    if (j["axes"][k].is_object() && j["axes"][k].contains("paths"))
      throw ConfigError("axes[" + std::to_string(k) + "].paths", "an axis group must come after the critical axis");
  for (size_t k = 0; k < j["axes"].size(); ++k)
    for (const char* f : {"tolerance", "probes", "bands"})
      if (k != spec.axis && j["axes"][k].is_object() && j["axes"][k].contains(f))
        throw ConfigError("axes[" + std::to_string(k) + "]." + f, "only the critical axis takes this");
  return sweep;
}

void check_lattice(const SweepConfig& lattice, const CriticalSpec& spec, size_t cells) {
  const std::string where = "axes[" + std::to_string(spec.axis) + "]";
  const std::vector<int> snap = lattice.snapshot_axes();
  if (std::find(snap.begin(), snap.end(), static_cast<int>(spec.axis)) != snap.end())
    throw ConfigError(where + ".path", "'" + lattice.axes[spec.axis].path +
                                           "' changes the steady gait (a model, dt, initial or snapshot field): each value tried would need its own "
                                           "snapshot; search a push or schedule field, or sweep this one as a grid");
  if (cells > kMaxLatticeCells)
    throw ConfigError(where + ".tolerance", "the lattice (" + std::to_string(spec.intervals + 1) + " values at each of " +
                                                std::to_string(cells / (spec.intervals + 1)) + " points) has more than " +
                                                std::to_string(kMaxLatticeCells) + " cells; raise the tolerance or split the grid");
}

CriticalConfig critical_from_json(const Json& j) {
  CriticalConfig c;
  c.lattice = sweep_from_json(critical_lattice_doc(j, c.spec));
  check_lattice(c.lattice, c.spec, c.lattice.cells());
  c.echo = c.lattice.echo;
  c.echo["critical"] = {{"axis", c.spec.axis}, {"path", c.lattice.axes[c.spec.axis].path}, {"start", c.spec.start},
                        {"stop", c.spec.stop}, {"tolerance", c.spec.tolerance}, {"intervals", c.spec.intervals},
                        {"probes", c.spec.probes}, {"bands", c.spec.bands}};
  c.hash = fnv1a_hex(c.echo.dump());
  return c;
}

std::vector<long> scan_indices(const CriticalSpec& s) {
  std::vector<long> out;
  const size_t parts = static_cast<size_t>(s.probes) + 1;
  for (size_t i = 0; i <= parts; ++i) {
    const long k = static_cast<long>(i * s.intervals / parts);
    if (out.empty() || out.back() != k) out.push_back(k);
  }
  return out;
}

namespace {

// bisect between lattice indices lo and hi whose walking differs: the adjacent pair (x, x + 1)
// where it changes
std::pair<long, long> bisect(long lo, long hi, const std::function<bool(long)>& walks) {
  const bool lo_walks = walks(lo);
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    (walks(mid) == lo_walks ? lo : hi) = mid;
  }
  return {lo, hi};
}

void find_bands(const std::vector<long>& scan, const std::function<CellOutcome(long)>& at,
                const std::function<bool(long)>& walks, CriticalPoint& p) {
  Band open;
  bool in_band = walks(scan.front());
  if (in_band) open.from = scan.front();
  for (size_t i = 0; i + 1 < scan.size(); ++i) {
    if (walks(scan[i]) == walks(scan[i + 1])) continue;
    const auto [x, y] = bisect(scan[i], scan[i + 1], walks);
    if (walks(x)) {  // a band ends
      open.to = x;
      open.above = y;
      open.outcome_above = at(y);
      p.bands.push_back(open);
      in_band = false;
    } else {  // one begins
      open = Band{};
      open.from = y;
      open.below = x;
      open.outcome_below = at(x);
      in_band = true;
    }
  }
  if (in_band) {
    open.to = scan.back();
    p.bands.push_back(open);
  }
}

}  // namespace

CriticalPoint search_point(const CriticalSpec& s, const std::function<CellOutcome(long)>& at_once) {
  std::map<long, CellOutcome> seen;
  const auto at = [&](long k) {
    auto it = seen.find(k);
    if (it == seen.end()) it = seen.emplace(k, at_once(k)).first;
    return it->second;
  };
  const auto walks = [&](long k) { return at(k) == CellOutcome::walking; };
  const std::vector<long> scan = scan_indices(s);
  for (long k : scan) at(k);
  CriticalPoint p;
  p.done = true;
  p.probe_runs = static_cast<int>(scan.size()) - 2;
  if (s.bands) {
    p.status = PointStatus::bands;
    find_bands(scan, at, walks, p);
  } else if (!walks(scan.front())) {
    p.status = PointStatus::fails_at_start;
    p.fell = scan.front();
    p.outcome = at(p.fell);
  } else {
    const auto first_fall = std::find_if(scan.begin(), scan.end(), [&](long k) { return !walks(k); });
    if (first_fall == scan.end()) {
      p.status = PointStatus::all_walk;
      p.survived = scan.back();
    } else {
      std::tie(p.survived, p.fell) = bisect(*(first_fall - 1), *first_fall, walks);
      p.outcome = at(p.fell);
    }
  }
  if (!s.bands)
    for (long k : scan)
      if (k > p.fell && p.fell >= 0 && walks(k)) p.islands.push_back(k);
  p.runs = static_cast<int>(seen.size());
  for (const auto& [k, o] : seen) p.undecided_runs += o == CellOutcome::undecided ? 1 : 0;
  return p;
}

}  // namespace reinit
