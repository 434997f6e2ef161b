#include "qp_test_util.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace wbc::test {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void make_random_qp(std::mt19937_64& rng, const RandomQpSpec& spec, QpProblem* problem) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = spec.n, me = spec.me, mi = spec.mi;
  if (!problem->resize(n, me, mi)) return;
  Eigen::MatrixXd gauss(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) gauss(i, j) = normal(rng);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(gauss).householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig[i] = spec.h_scale * std::pow(spec.condition, uniform(rng));
  if (n > 1) {
    eig[0] = spec.h_scale;
    eig[n - 1] = spec.h_scale * spec.condition;
  }
  Eigen::MatrixXd h = q * eig.asDiagonal() * q.transpose();
  h = 0.5 * (h + h.transpose()).eval();
  problem->H = h;
  Eigen::VectorXd x0(n), xu(n);
  for (int i = 0; i < n; ++i) x0[i] = normal(rng);
  for (int i = 0; i < n; ++i) xu[i] = x0[i] + spec.pull * normal(rng) / std::sqrt(double(n));
  // Unconstrained minimiser xu: g = -H xu.
  problem->g = -h * xu;
  for (int r = 0; r < me; ++r) {
    for (int j = 0; j < n; ++j) problem->A_eq(r, j) = normal(rng);
    problem->b_eq[r] = problem->A_eq.row(r).dot(x0);
  }
  for (int r = 0; r < mi; ++r) {
    for (int j = 0; j < n; ++j) problem->C(r, j) = normal(rng);
    const double norm = problem->C.row(r).norm();
    const double v = problem->C.row(r).dot(x0);
    const double kind = uniform(rng);
    const double a = spec.margin * norm * uniform(rng) * uniform(rng);
    const double b = spec.margin * norm * uniform(rng) * uniform(rng);
    if (kind < spec.two_sided) {
      if (uniform(rng) < spec.zero_width) {
        problem->l[r] = v;
        problem->u[r] = v;
      } else {
        problem->l[r] = v - a;
        problem->u[r] = v + b;
      }
    } else if (kind < spec.two_sided + spec.one_sided) {
      if (uniform(rng) < 0.5) {
        problem->l[r] = v - a;
      } else {
        problem->u[r] = v + b;
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    if (uniform(rng) >= spec.bound_fraction) continue;
    const double k = uniform(rng);
    const double a = spec.margin * uniform(rng), b = spec.margin * uniform(rng);
    if (k < 0.5) {
      problem->x_lower[j] = x0[j] - a;
      problem->x_upper[j] = x0[j] + b;
    } else if (k < 0.75) {
      problem->x_lower[j] = x0[j] - a;
    } else {
      problem->x_upper[j] = x0[j] + b;
    }
  }
}

double objective(const QpProblem& p, const Eigen::VectorXd& x) {
  const Eigen::MatrixXd h = p.H;
  const Eigen::VectorXd g = p.g;
  return 0.5 * x.dot(h * x) + g.dot(x);
}

KktResiduals kkt_residuals(const QpProblem& p, const QpWorkspace& ws) {
  KktResiduals res;
  const int n = p.n;
  const Eigen::MatrixXd h = p.H;
  const Eigen::VectorXd x = ws.x;
  const Eigen::MatrixXd a = p.A_eq;
  const Eigen::MatrixXd c = p.C;
  const Eigen::VectorXd y = ws.y_eq, z = ws.z_in, zb = ws.z_bound;
  Eigen::VectorXd grad = h * x + Eigen::VectorXd(p.g);
  Eigen::VectorXd forces = Eigen::VectorXd::Zero(n);
  double mult_scale = 1.0;
  if (p.me > 0) forces += a.transpose() * y;
  if (p.mi > 0) forces += c.transpose() * z;
  forces += zb;
  // Scale: magnitudes of the terms that should cancel.
  double scale =
      1.0 + (h.cwiseAbs() * x.cwiseAbs()).maxCoeff() + Eigen::VectorXd(p.g).cwiseAbs().maxCoeff();
  if (p.me > 0) scale += (a.cwiseAbs().transpose() * y.cwiseAbs()).maxCoeff();
  if (p.mi > 0) scale += (c.cwiseAbs().transpose() * z.cwiseAbs()).maxCoeff();
  scale += zb.cwiseAbs().maxCoeff();
  res.stationarity = (grad - forces).cwiseAbs().maxCoeff() / scale;
  mult_scale = scale;
  const auto side = [&](double value, double lo, double hi, double norm, double mult) {
    const double unit =
        norm + std::fabs(std::isfinite(lo) ? lo : 0.0) + std::fabs(std::isfinite(hi) ? hi : 0.0);
    res.primal = std::max(res.primal, (lo - value) / unit);
    res.primal = std::max(res.primal, (value - hi) / unit);
    // Sign: positive only if the lower side can be active, negative only at the upper one.
    const double wrong_pos = (lo == -kInf) ? std::max(mult, 0.0) : 0.0;
    const double wrong_neg = (hi == kInf) ? std::max(-mult, 0.0) : 0.0;
    res.dual_sign = std::max(res.dual_sign, std::max(wrong_pos, wrong_neg) / mult_scale);
    // Complementarity: a positive multiplier needs value at lo, a negative one value at hi.
    double comp = 0.0;
    if (mult > 0.0 && std::isfinite(lo)) comp = mult * (value - lo) / norm;
    if (mult < 0.0 && std::isfinite(hi)) comp = -mult * (hi - value) / norm;
    res.complementarity = std::max(
        res.complementarity, std::fabs(comp) / (mult_scale * (1.0 + x.cwiseAbs().maxCoeff())));
  };
  for (int i = 0; i < p.me; ++i) {
    const double norm = std::max(a.row(i).norm(), 1e-300);
    const double v = a.row(i).dot(x);
    res.primal = std::max(res.primal, std::fabs(v - p.b_eq[i]) / (norm + std::fabs(p.b_eq[i])));
  }
  for (int i = 0; i < p.mi; ++i) {
    const double norm = std::max(c.row(i).norm(), 1e-300);
    side(c.row(i).dot(x), p.l[i], p.u[i], norm, z[i]);
  }
  for (int j = 0; j < n; ++j) side(x[j], p.x_lower[j], p.x_upper[j], 1.0, zb[j]);
  return res;
}

}  // namespace wbc::test
