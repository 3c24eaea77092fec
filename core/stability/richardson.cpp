#include "core/stability/richardson.h"

#include <cmath>

namespace reinit {

Richardson richardson(double f_h, double f_h2, double f_h4) {
  Richardson r;
  r.f[0] = f_h, r.f[1] = f_h2, r.f[2] = f_h4;
  r.extrapolated = f_h4;
  const double d1 = f_h - f_h2, d2 = f_h2 - f_h4;
  if (d1 == 0.0 && d2 == 0.0) {
    r.exact = r.converging = true;
    return r;
  }
  const double ratio = d2 != 0.0 ? d1 / d2 : INFINITY;
  if (std::isfinite(ratio) && ratio > 1.5) {
    r.order = std::log2(ratio);
    r.extrapolated = f_h4 - d2 / (ratio - 1.0);  // 2^p = ratio: f(h/4) + (f(h/4) - f(h/2)) / (2^p - 1)
    r.converging = true;
  }
  r.error_h = std::fabs(f_h - r.extrapolated);
  return r;
}

Json richardson_json(const Richardson& r) {
  return Json{{"values", {r.f[0], r.f[1], r.f[2]}},
              {"order", r.order},
              {"extrapolated", r.extrapolated},
              {"error_h", r.error_h},
              {"converging", r.converging}};
}

}  // namespace reinit
