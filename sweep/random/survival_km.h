// Survival estimates for first-passage times with right censoring (docs/random_pushes.md): the
// Kaplan-Meier curve with Greenwood variance and a log-log transformed 95 % band, and the
// restricted mean survival time up to tau (the area under the curve) with its Greenwood-based
// variance. Without censoring the restricted mean up to the longest time is the sample mean.
#pragma once

#include <vector>

namespace reinit {

struct Observation {
  double time = 0;     // time of the fall, or of the end of observation
  bool event = false;  // fell at `time` (false: censored there, still walking)
};

// the curve at each distinct time at which something happened (an event or a censoring)
struct KmPoint {
  double t = 0;
  int at_risk = 0;   // observations with time >= t [1]
  int events = 0;    // falls at t [1]
  int censored = 0;  // censored at t [1]
  double s = 1;      // S(t), right-continuous: survival just after t
  double greenwood = 0;  // sum over event times <= t of d / (n (n - d)) (inf once S is 0)
  double lo = 1, hi = 1;  // 95 % band (log-log transform)
};

struct Interval {
  double estimate = 0, lo = 0, hi = 0, se = 0;
};

std::vector<KmPoint> kaplan_meier(std::vector<Observation> obs);

// S(t) just after t, and its 95 % log-log band, from the curve (S = 1 before the first point)
KmPoint survival_at(const std::vector<KmPoint>& curve, double t);

// integral of S from 0 to tau with 95 % normal interval from the Greenwood-based variance
// sum_j A_j^2 d_j / (n_j (n_j - d_j)), A_j the area under S from t_j to tau (event times t_j <= tau)
Interval restricted_mean(const std::vector<KmPoint>& curve, double tau);

}  // namespace reinit
