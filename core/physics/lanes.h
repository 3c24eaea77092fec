// The physics over lanes (core/physics/physics-inl.h) behind run-time dispatch: Highway picks the best
// instruction set of the machine once (AVX-512, AVX2, SSE4, or scalar as the fallback) and
// every call runs that one. A batch of `width` walkers (1, 2, 4 or 8) is structure-of-arrays,
// component i of lane j at x[i * width + j]; width 1 is the layout of a State, so the scalar
// walker is the batch of one. A walker's bits do not depend on its lane, the width or the
// instruction set (tests/lanes_test.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/model/model.h"
#include "core/model/state.h"
#include "core/physics/switches.h"

namespace reinit {

constexpr int kMaxLanes = 8;
constexpr int kTermsSize = 17;  // the doubles of a Terms (T_r, T_p, T_bsp, F_g, u0), in order

// the discrete state of a batch, per lane (contact as 0 or 1); for width w, index j < w
struct LaneDiscrete {
  double contact[2][kMaxLanes] = {};
  double anchor[2][kMaxLanes] = {};
  double phi_c[kMaxLanes] = {};
  double push[kMaxLanes] = {};
  void set(int lane, const Discrete& d);
};

// the name of the instruction set in use ("AVX3" is AVX-512, "AVX2", "SSE4", "SCALAR")
const char* simd_target();
// doubles per vector of that instruction set
int simd_lanes();
// use the named instruction set (of simd_targets_available(); "" = the best the machine has)
// from now on, for comparisons and benchmarks; false if it is unknown or unsupported here
bool force_simd_target(const std::string& name);
std::vector<std::string> simd_targets_available();

// dx/dt of `width` walkers; terms (kTermsSize x width, may be null) receives the torques
void rhs_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x, double* dx, double* terms);

// the generalized forces Q (6 x width) of `width` walkers, and their terms (may be null)
void forces_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x, double* q, double* terms);

// the doubles of stage buffers an RK4 step of `width` walkers needs
constexpr size_t rk4_work_size(int width) { return 5 * static_cast<size_t>(kStateSize) * static_cast<size_t>(width); }

// one RK4 step of `width` walkers in place, lane j with step dt[j]; terms (may be null) of the
// first stage; work holds rk4_work_size(width) doubles
void rk4_lanes(int width, const Model& m, const LaneDiscrete& d, double* x, const double* dt, double* work,
               double* terms);

// what the batch engine keeps per lane between steps (lane j at [j]), as Run::end_step keeps it
// for one run: the running maxima of |active torque| per body weight (hip, knee, ankle over both
// legs; then the same over the legs whose foot was on the ground in the step) and the lowest
// hip height (x2) of the steps that did not diverge
struct LaneTrack {
  double peak[6][kMaxLanes] = {};
  double min_h[kMaxLanes] = {};
};

// after an RK4 step of `width` walkers from x0 to x with the discrete state d (terms: its first
// stage's): fire[j] = 1 where one of the events between steps can fire (divergence, a posture
// neuron's onset, touchdown, release, fall: Walker::may_have_events), else 0; and the track
// updated as Run::end_step updates a run's peaks and lowest hip height
void guards_lanes(int width, const Model& m, const LaneDiscrete& d, const double* x0, const double* x,
                  const double* terms, LaneTrack& track, double* fire);

// the switched field (core/stability/switched_rhs.h) of `width` walkers, all with the switches `modes`:
// dx/dt, an RK4 step (work as rk4_lanes'), and the switching functions z (sw::count x width,
// the clip's with the other bits as given)
void switched_rhs_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, const double* x, double* dx);
void switched_rk4_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, double* x, const double* dt,
                        double* work);
void switch_values_lanes(int width, const Model& m, const LaneDiscrete& d, Modes modes, const double* x, double* z);

// sin and cos of n angles (n a multiple of width) as the lanes compute them, for tests and benchmarks
void sincos_lanes(int width, const double* a, double* s, double* c, size_t n);

}  // namespace reinit
