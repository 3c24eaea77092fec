#include "sweep/run/prefix_cache.h"

#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <mutex>
#include <string>
#include <utility>

namespace reinit {

namespace {

// an axis whose field acts only from the first push's onset on
bool acts_from_onset(const std::string& path, bool push_schedule) {
  const auto ends_with = [&](const char* tail) {
    const size_t n = std::strlen(tail);
    return path.size() >= n && path.compare(path.size() - n, n, tail) == 0;
  };
  if (path.rfind("pushes[", 0) == 0 && path.find('.') == path.find("].") + 1 &&
      (ends_with("].force") || ends_with("].duration")))
    return true;
  // a perturbation's jump (not its onset): delta.*, direction.*, scale.*, size
  if (path.rfind("perturb[", 0) == 0) {
    const size_t dot = path.find("].");
    if (dot != std::string::npos) {
      const std::string rest = path.substr(dot + 2);
      if (rest == "size" || rest.rfind("delta.", 0) == 0 || rest.rfind("direction.", 0) == 0 ||
          rest.rfind("scale.", 0) == 0)
        return true;
    }
  }
  return push_schedule && path.rfind("phi_c_schedule.values[", 0) == 0 && path.back() == ']';
}

// FNV-1a over every field's value, through the scenario's field lists
class FieldHash {
 public:
  void num(const char*, double& v, const char*, Range) { bytes(&v, sizeof v); }
  void integer(const char*, int& v, int, int) { bytes(&v, sizeof v); }
  void flag(const char*, bool& v) { bytes(&v, sizeof v); }
  void text(const char*, std::string& v) {
    const size_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), n);
  }
  template <class E>
  void choice(const char*, E& v, std::initializer_list<std::pair<const char*, E>>) { bytes(&v, sizeof v); }
  template <class T>
  void object(const char*, T& sub) { visit_fields(sub, *this); }
  template <class T>
  void list(const char*, std::vector<T>& items) {
    const size_t n = items.size();
    bytes(&n, sizeof n);
    for (T& item : items) visit_fields(item, *this);
  }
  void numbers(const char*, std::vector<double>& v, const char*, Range) {
    const size_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), n * sizeof(double));
  }
  std::uint64_t value() const { return h_; }

 private:
  void bytes(const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= c[i];
      h_ *= 1099511628211ull;
    }
  }
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace

struct PrefixCache::Group {
  size_t first = 0;  // the group's lowest cell: its prefix is walked, its key decides who shares
  size_t size = 0;
  std::uint64_t key = 0;  // of the first cell's scenario (a few bytes per group, however many groups)
  std::once_flag walked;
  std::shared_ptr<const RunPrefix> prefix;
  std::atomic<size_t> left{0};  // cells not done yet
};

std::vector<int> prefix_axes(const SweepConfig& cfg) {
  const bool push_schedule = cfg.base.phi_c_schedule.reference == ScheduleRef::push;
  std::vector<int> before_onset;
  for (size_t a = 0; a < cfg.axes.size(); ++a)
    if (!acts_from_onset(cfg.axes[a].path, push_schedule)) before_onset.push_back(static_cast<int>(a));
  return before_onset;
}

PrefixCache::PrefixCache(const SweepConfig& cfg, const std::vector<size_t>& cells) : cfg_(&cfg) {
  groups_ = CellCombos(cfg, prefix_axes(cfg));
  for (size_t cell : cells) {
    std::unique_ptr<Group>& g = by_combo_[group_of(cell)];
    if (!g) {
      g = std::make_unique<Group>();
      g->first = cell;
    }
    g->first = std::min(g->first, cell);
    ++g->size;
    ++g->left;
  }
}

PrefixCache::~PrefixCache() = default;

size_t PrefixCache::group_of(size_t cell) const { return groups_.of(cell); }

std::uint64_t PrefixCache::key(const Scenario& sc) {
  Scenario k = sc;
  for (Push& p : k.pushes) {
    p.force = 0;
    p.duration = 0;
    p.shape = PushShape::square;
  }
  for (Perturbation& p : k.perturb) {
    const Onset on = p.onset;
    p = Perturbation{};
    p.onset = on;
  }
  if (k.phi_c_schedule.reference == ScheduleRef::push) k.phi_c_schedule.values.clear();
  FieldHash h;
  visit_fields(k, h);
  return h.value();
}

std::shared_ptr<const RunPrefix> PrefixCache::get(size_t cell, const Scenario& sc, const Snapshot* start) {
  const auto it = by_combo_.find(group_of(cell));
  if (it == by_combo_.end() || it->second->size < 2) return nullptr;
  Group& g = *it->second;
  // walked once, from the group's first cell whichever cell asks first (the others wait);
  // the steps are counted once
  std::call_once(g.walked, [&] {
    const Scenario sc0 = cfg_->cell_scenario(g.first);
    g.key = key(sc0);
    g.prefix = run_prefix(make_model(sc0.model), sc0, start);
    if (g.prefix) steps_ += prefix_steps(*g.prefix);
  });
  if (key(sc) != g.key) return nullptr;  // not the same run up to the onset
  return g.prefix;
}

void PrefixCache::done(size_t cell) {
  const auto it = by_combo_.find(group_of(cell));
  if (it != by_combo_.end() && --it->second->left == 0) it->second->prefix.reset();
}

}  // namespace reinit
