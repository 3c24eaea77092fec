#include "core/stability/floquet.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace reinit {

Linearisation fd_jacobian(const SectionMap& f, const Eigen::VectorXd& y, double h) {
  Linearisation L;
  const Eigen::Index n = y.size();
  Eigen::VectorXd yp = y, ym = y, np, nm, op, om;
  for (Eigen::Index j = 0; j < n; ++j) {
    yp[j] = y[j] + h;
    ym[j] = y[j] - h;
    if (!f(yp, np, op) || !f(ym, nm, om)) return L;
    if (j == 0) {
      L.A.resize(np.size(), n);
      L.C.resize(op.size(), n);
    }
    L.A.col(j) = (np - nm) / (2 * h);
    L.C.col(j) = (op - om) / (2 * h);
    yp[j] = ym[j] = y[j];
  }
  L.ok = true;
  return L;
}

FixedPoint newton_fixed_point(const SectionMap& f, const Eigen::VectorXd& y0, double h, double tol, int max_iter) {
  FixedPoint fp;
  fp.y = y0;
  Eigen::VectorXd next, out;
  if (!f(fp.y, next, out)) {
    fp.failure = "the map fails at the start";
    return fp;
  }
  Eigen::VectorXd r = next - fp.y;
  fp.residual = r.cwiseAbs().maxCoeff();
  fp.outputs = out;
  for (; fp.iterations < max_iter && !(fp.residual < tol); ++fp.iterations) {
    Linearisation L = fd_jacobian(f, fp.y, h);
    if (!L.ok) L = fd_jacobian(f, fp.y, 0.1 * h);  // a perturbation met a failing stride: closer in
    if (!L.ok) {
      fp.failure = "the map fails near the iterate";
      return fp;
    }
    const Eigen::MatrixXd J = L.A - Eigen::MatrixXd::Identity(L.A.rows(), L.A.cols());
    const Eigen::VectorXd step = J.fullPivLu().solve(-r);
    // halve the step until the residual falls
    bool better = false;
    for (double lambda = 1.0; lambda > 1e-3 && !better; lambda *= 0.5) {
      const Eigen::VectorXd trial = fp.y + lambda * step;
      if (!f(trial, next, out)) continue;
      const Eigen::VectorXd rt = next - trial;
      const double res = rt.cwiseAbs().maxCoeff();
      if (res < fp.residual) fp.y = trial, r = rt, fp.residual = res, fp.outputs = out, better = true;
    }
    if (!better) {
      fp.failure = "Newton stalled at residual " + std::to_string(fp.residual);
      return fp;
    }
  }
  fp.converged = fp.residual < tol;
  if (!fp.converged && fp.failure.empty()) fp.failure = "no convergence in " + std::to_string(max_iter) + " Newton steps";
  return fp;
}

std::vector<std::complex<double>> multipliers_of(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  std::vector<std::complex<double>> mu(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  std::stable_sort(mu.begin(), mu.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
    return a.imag() > b.imag();
  });
  return mu;
}

namespace {

double moduli_difference(const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
  double d = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::fabs(std::abs(a[i]) - std::abs(b[i])));
  return d;
}

}  // namespace

Floquet floquet_at(const SectionMap& f, const Eigen::VectorXd& y, const FloquetSettings& s) {
  Floquet fq;
  std::vector<std::complex<double>> prev;
  Linearisation prev_lin;
  double h = s.h0;
  for (int k = 0; k <= s.halvings; ++k, h /= 4) {
    Linearisation L = fd_jacobian(f, y, h);
    if (!L.ok) {  // the map fails this far from the fixed point: try the next, smaller step
      fq.failure = "the map fails within " + std::to_string(h) + " of the fixed point";
      prev.clear();
      continue;
    }
    std::vector<std::complex<double>> mu = multipliers_of(L.A);
    fq.steps_tried.push_back(h);
    fq.dominant_tried.push_back(std::abs(mu[0]));
    if (!prev.empty()) {
      const double d = moduli_difference(prev, mu);
      fq.agreement = std::isnan(fq.agreement) ? d : std::min(fq.agreement, d);
      if (d <= s.tolerance) {
        fq.ok = true;
        fq.h = h;
        fq.agreement = d;
        fq.multipliers = mu;
        fq.lin = std::move(L);
        return fq;
      }
    }
    prev = std::move(mu);
  }
  if (!std::isnan(fq.agreement) || fq.failure.empty())
    fq.failure = "the multipliers at successive steps never agreed within " + std::to_string(s.tolerance) +
                 " (best " + std::to_string(fq.agreement) + ")";
  return fq;
}

double gait_sensitivity_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::VectorXd& b,
                             std::vector<double>* parts, int max_strides) {
  Eigen::VectorXd x = b;
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(C.rows());
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  int k = 0;
  for (; k < max_strides; ++k) {
    const Eigen::VectorXd e = C * x;
    sq += e.cwiseProduct(e);
    if (x.cwiseAbs().maxCoeff() < 1e-15 * scale) break;
    x = A * x;
    if (!x.allFinite()) break;
  }
  if (k == max_strides || !x.allFinite()) return NAN;
  if (parts) {
    parts->clear();
    for (Eigen::Index i = 0; i < sq.size(); ++i) parts->push_back(std::sqrt(sq[i]));
  }
  return std::sqrt(sq.sum());
}

}  // namespace reinit
