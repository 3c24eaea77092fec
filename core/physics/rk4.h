// Classic fixed-step fourth-order Runge-Kutta. The stepper owns its stage buffers, so a step
// never allocates; Sys is any callable sys(x, dxdt) (static dispatch, no virtual calls).
#pragma once

namespace reinit {

template <class Vec>
class Rk4 {
 public:
  // advance x by dt in place
  template <class Sys>
  void step(const Sys& sys, Vec& x, double dt) {
    const double h2 = 0.5 * dt, h6 = dt / 6.0;
    sys(x, k1_);
    tmp_ = x + h2 * k1_;
    sys(tmp_, k2_);
    tmp_ = x + h2 * k2_;
    sys(tmp_, k3_);
    tmp_ = x + dt * k3_;
    sys(tmp_, k4_);
    x += h6 * (k1_ + 2.0 * (k2_ + k3_) + k4_);
  }

 private:
  Vec k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace reinit
