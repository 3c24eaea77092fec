#include "sweep/random/survival_km.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reinit {

namespace {

constexpr double kZ = 1.959963984540054;  // two-sided 95 % normal quantile

void band(KmPoint& p) {
  if (p.s >= 1.0 || p.s <= 0.0 || !std::isfinite(p.greenwood)) {
    p.lo = p.hi = p.s;
    return;
  }
  const double ls = std::log(p.s);  // < 0
  const double w = kZ * std::sqrt(p.greenwood) / ls;
  p.lo = std::pow(p.s, std::exp(-w));
  p.hi = std::pow(p.s, std::exp(w));
}

}  // namespace

std::vector<KmPoint> kaplan_meier(std::vector<Observation> obs) {
  std::sort(obs.begin(), obs.end(), [](const Observation& a, const Observation& b) { return a.time < b.time; });
  std::vector<KmPoint> out;
  int at_risk = static_cast<int>(obs.size());
  double s = 1.0, gw = 0.0;
  for (size_t i = 0; i < obs.size();) {
    KmPoint p;
    p.t = obs[i].time;
    p.at_risk = at_risk;
    for (; i < obs.size() && obs[i].time == p.t; ++i) (obs[i].event ? p.events : p.censored)++;
    if (p.events > 0) {
      const double n = p.at_risk, d = p.events;
      s *= 1.0 - d / n;
      gw += p.events < p.at_risk ? d / (n * (n - d)) : std::numeric_limits<double>::infinity();
    }
    p.s = s;
    p.greenwood = gw;
    band(p);
    at_risk -= p.events + p.censored;
    out.push_back(p);
  }
  return out;
}

KmPoint survival_at(const std::vector<KmPoint>& curve, double t) {
  KmPoint p;
  p.t = t;
  p.at_risk = curve.empty() ? 0 : curve.front().at_risk;
  for (const KmPoint& c : curve) {
    if (c.t > t) {
      p.at_risk = c.at_risk;
      return p;
    }
    p.s = c.s, p.greenwood = c.greenwood, p.lo = c.lo, p.hi = c.hi;
    p.at_risk = c.at_risk - c.events - c.censored;
  }
  return p;
}

Interval restricted_mean(const std::vector<KmPoint>& curve, double tau) {
  // the step function's pieces [t_j, t_{j+1}) up to tau, each at the survival after t_j
  std::vector<double> area_after;  // A at each point: area under S from its time to tau
  area_after.resize(curve.size());
  double a = 0.0;
  for (size_t j = curve.size(); j-- > 0;) {
    const double end = j + 1 < curve.size() ? std::min(curve[j + 1].t, tau) : tau;
    if (curve[j].t < tau) a += curve[j].s * (end - curve[j].t);
    area_after[j] = a;
  }
  Interval r;
  const double first = curve.empty() ? tau : std::min(curve.front().t, tau);
  r.estimate = first + (curve.empty() ? 0.0 : area_after.front());
  double var = 0.0;
  for (size_t j = 0; j < curve.size(); ++j) {
    const KmPoint& p = curve[j];
    if (p.events == 0 || p.t > tau || p.events >= p.at_risk) continue;  // S = 0 after: no area left
    const double n = p.at_risk, d = p.events;
    var += area_after[j] * area_after[j] * d / (n * (n - d));
  }
  r.se = std::sqrt(var);
  r.lo = std::max(0.0, r.estimate - kZ * r.se);
  r.hi = r.estimate + kZ * r.se;
  return r;
}

}  // namespace reinit
