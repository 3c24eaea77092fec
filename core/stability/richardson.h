// Richardson extrapolation of a smooth quantity computed at steps h, h/2 and h/4 (docs/model.md,
// "Numerical resolution"): the observed order p from the ratio of successive differences,
// the extrapolated value f(h/4) + (f(h/4) - f(h/2)) / (2^p - 1), and the error of each
// computed value against it. Only for quantities that converge smoothly in h (the located
// gait's period, speed and multipliers); event-limited answers (boundaries, outcomes) do not.
#pragma once

#include "core/io/config_io.h"

namespace reinit {

struct Richardson {
  double f[3] = {0, 0, 0};  // at h, h/2, h/4
  double order = 0;         // observed: log2((f[0] - f[1]) / (f[1] - f[2]))
  double extrapolated = 0;  // f[2] + (f[2] - f[1]) / (2^order - 1)
  double error_h = 0;       // |f[0] - extrapolated|: the error of the value at h
  // the differences shrink by a factor above 1.5 (observed order above 0.58): the
  // extrapolation applies; else extrapolated is f[2] and order 0
  bool converging = false;
  // f[0] == f[1] == f[2]: nothing to resolve (order and errors 0)
  bool exact = false;
};

Richardson richardson(double f_h, double f_h2, double f_h4);

// {values, order, extrapolated, error_h, converging}
Json richardson_json(const Richardson& r);

}  // namespace reinit
