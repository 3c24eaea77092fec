#include "core/model/push_process.h"

#include <algorithm>
#include <cmath>

#include "core/io/error.h"
#include "core/model/philox.h"

namespace reinit {

namespace {

// the draws of one BSP, each from its own counter
enum Slot : std::uint32_t { kArrive = 0, kDelay1, kDelay2, kPhase1, kPhase2, kForce1, kForce2, kDirection };

double draw(const ProcessDistribution& d, const PushProcess& p, std::uint32_t k, std::uint32_t s1, std::uint32_t s2) {
  if (!d.given()) return 0.0;
  const double u1 = process_uniform(p.seed, p.realisation, k, s1);
  const double u2 = d.normal.sd > 0 ? process_uniform(p.seed, p.realisation, k, s2) : 0.5;
  return d.at(u1, u2);
}

void check_distribution(const ProcessDistribution& d, const std::string& at, double lo, double hi, const char* unit) {
  const int kinds = !d.uniform.empty() + !d.log_uniform.empty() + !d.choice.empty() + (d.normal.sd > 0);
  if (kinds > 1) throw ConfigError(at, "give one of uniform, normal, log_uniform, choice (got " + std::to_string(kinds) + ")");
  for (const auto* pair : {&d.uniform, &d.log_uniform}) {
    const std::string name = at + (pair == &d.uniform ? ".uniform" : ".log_uniform");
    if (!pair->empty() && (pair->size() != 2 || !((*pair)[0] <= (*pair)[1])))
      throw ConfigError(name, "expected [lo, hi] with lo <= hi, got " + std::to_string(pair->size()) + " values");
  }
  const auto in = [&](double x, const std::string& name) {
    if (!(x >= lo && x <= hi))
      throw ConfigError(name, "value " + format_number(x) + " out of range [" + format_number(lo) + ", " +
                                  format_number(hi) + "] " + unit);
  };
  for (double x : d.uniform) in(x, at + ".uniform");
  for (double x : d.log_uniform) in(x, at + ".log_uniform");
  for (double x : d.choice) in(x, at + ".choice");
  if (d.normal.sd > 0) in(d.normal.mean, at + ".normal.mean");
  if (d.normal.sd == 0 && d.normal.mean != 0)
    throw ConfigError(at + ".normal.sd", "a normal distribution needs sd > 0 (for a constant use a number)");
}

}  // namespace

double ProcessDistribution::at(double u1, double u2) const {
  if (!uniform.empty()) return uniform[0] + u1 * (uniform[1] - uniform[0]);
  if (!log_uniform.empty()) return log_uniform[0] * std::pow(log_uniform[1] / log_uniform[0], u1);
  if (!choice.empty()) {
    const size_t i = std::min(choice.size() - 1, static_cast<size_t>(u1 * static_cast<double>(choice.size())));
    return choice[i];
  }
  if (normal.sd > 0) return normal.mean + normal.sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  return 0.0;
}

double push_impulse(PushShape shape, double force, long len, double dt) {
  return shape == PushShape::square ? force * static_cast<double>(len) * dt
                                    : force * dt / std::sin(kPi / (2.0 * static_cast<double>(len)));
}

double process_uniform(int seed, int realisation, std::uint32_t bsp_index, std::uint32_t slot) {
  const PhiloxCounter c = {bsp_index, slot, static_cast<std::uint32_t>(realisation), 0x70757368u};  // "push"
  const PhiloxKey k = {static_cast<std::uint32_t>(seed), 0x72656e74u};
  return philox_uniform(philox4x32_10(c, k));
}

ProcessDraw draw_push(const PushProcess& p, std::uint32_t k, double step_period) {
  ProcessDraw d;
  d.arrives = process_uniform(p.seed, p.realisation, k, kArrive) < p.probability;
  if (!d.arrives) return d;
  d.delay = draw(p.delay, p, k, kDelay1, kDelay2);
  if (p.phase.given()) d.delay += draw(p.phase, p, k, kPhase1, kPhase2) * step_period;
  d.delay = std::max(0.0, d.delay);  // a normal's tail before the BSP starts at it
  const double magnitude = draw(p.force, p, k, kForce1, kForce2);
  bool forward = p.direction == PushDirection::forward;
  if (p.direction == PushDirection::both) forward = process_uniform(p.seed, p.realisation, k, kDirection) < 0.5;
  d.force = forward ? -magnitude : magnitude;
  return d;
}

void validate_push_process(const PushProcess& p, double dt, bool snapshot_start) {
  check_distribution(p.delay, "push_process.delay", 0.0, 100.0, "s");
  check_distribution(p.phase, "push_process.phase", 0.0, 100.0, "step periods");
  check_distribution(p.force, "push_process.force", -1e5, 1e5, "N");
  if (!p.active()) return;
  if (!p.force.given())
    throw ConfigError("push_process.force", p.kind == ProcessKind::kick ? "a kick process draws each kick's size from the force distribution: give one"
                                                                       : "a push process needs a force distribution");
  if (p.kind == ProcessKind::kick && scaled_unit(p.kick.direction, p.kick.scale).isZero(0.0))
    throw ConfigError("push_process.kick.direction", "every coordinate is 0: a kick process needs a direction");
  if (p.duration < dt)
    throw ConfigError("push_process.duration",
                      "value " + format_number(p.duration) + " is shorter than dt (" + format_number(dt) + ")");
  if (!snapshot_start)
    throw ConfigError("push_process", "a push process starts from the steady gait: needs start \"snapshot\"");
}

void normalise_push_process(Json& sc) {
  if (!sc.is_object() || !sc.contains("push_process") || !sc["push_process"].is_object()) return;
  Json& p = sc["push_process"];
  for (const char* key : {"force", "delay", "phase"})
    if (p.contains(key) && p[key].is_number()) p[key] = Json{{"choice", Json::array({p[key]})}};
}

}  // namespace reinit
