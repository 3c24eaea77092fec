// Floquet multipliers of a Poincare map, for any map given as a function: its fixed point by
// Newton, a central finite-difference Jacobian whose step is chosen by a convergence test (the
// multipliers at h and h/4 agree), the eigenvalues, and the gait sensitivity norm (Hobbelen &
// Wisse 2007) of chosen outputs for an impulse disturbance. core/stability/gait_stability.h applies it to
// the located stride map; tests/stride_map_test.cpp to maps whose multipliers are known.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace reinit {

// y -> next = P(y), with the outputs (gait indicators) of that application; false if P fails at y
using SectionMap = std::function<bool(const Eigen::VectorXd& y, Eigen::VectorXd& next, Eigen::VectorXd& outputs)>;

struct Linearisation {
  bool ok = false;
  Eigen::MatrixXd A;  // dP/dy
  Eigen::MatrixXd C;  // d outputs / dy
};

// central differences with step h in every coordinate
Linearisation fd_jacobian(const SectionMap& f, const Eigen::VectorXd& y, double h);

struct FixedPoint {
  bool converged = false;
  Eigen::VectorXd y, outputs;
  double residual = NAN;  // max |P(y) - y| [coordinate units]
  int iterations = 0;
  std::string failure;
};

// Newton on P(y) - y from y0 with FD Jacobians of step h, until the residual is below tol
FixedPoint newton_fixed_point(const SectionMap& f, const Eigen::VectorXd& y0, double h, double tol, int max_iter = 12);

// eigenvalues sorted by modulus, largest first
std::vector<std::complex<double>> multipliers_of(const Eigen::MatrixXd& A);

struct FloquetSettings {
  double h0 = 1e-4;          // first FD step [coordinate units]
  int halvings = 5;          // steps tried: h0, h0/4, ..., h0/4^halvings
  double tolerance = 1e-3;   // multipliers at h and h/4 agree: max modulus difference, sorted
};

struct Floquet {
  bool ok = false;
  std::string failure;
  std::vector<std::complex<double>> multipliers;  // at the chosen step, largest modulus first
  double h = NAN;          // the chosen FD step: the finer of the first agreeing pair
  double agreement = NAN;  // max over sorted moduli of |mu(h) - mu(4h)|
  std::vector<double> steps_tried, dominant_tried;  // every step and its dominant modulus
  Linearisation lin;       // at the chosen step
  double dominant_modulus() const { return multipliers.empty() ? NAN : std::abs(multipliers[0]); }
};

Floquet floquet_at(const SectionMap& f, const Eigen::VectorXd& y, const FloquetSettings& s = FloquetSettings{});

// the H2 norm of the outputs' response to a unit impulse that moves the state by b at the
// section: sqrt(sum over strides k >= 0 of |C A^k b|^2); per output in `parts`. NaN when the
// response does not decay within max_strides
double gait_sensitivity_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::VectorXd& b,
                             std::vector<double>* parts = nullptr, int max_strides = 100000);

}  // namespace reinit
