#include "clearance/motion/dmp.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace clearance {
namespace {

// Sub-steps stay at this fraction of the stability bound: at the bound the
// step matrix has an eigenvalue of modulus 1 (no decay), at half of it the
// error is damped and first-order accurate.
constexpr double kSubstepFractionOfStabilityBound = 0.5;

// Neighbouring Gaussians cross at half height: exp(-h (dc/2)^2) = 1/2.
constexpr double kHalfHeightWidthFactor = 4.0 * 0.69314718055994530942;  // 4 ln 2

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw std::invalid_argument("Dmp: " + field + " " + why);
}

void require_finite_vector(const Eigen::Ref<const Eigen::VectorXd>& value, Eigen::Index size, const char* field) {
  if (value.size() != size) {
    fail(field, "has " + std::to_string(value.size()) + " entries, expected " + std::to_string(size));
  }
  if (!value.allFinite()) fail(field, "has a non-finite entry");
}

// f(s) = sum_i psi_i w_i s / sum_i psi_i, with the exponents shifted by their
// maximum so that the largest psi is 1 (the ratio is unchanged, never 0/0).
// s must be finite; it is clamped to the phase's range [0, 1].
void evaluate_forcing(double s, const Eigen::VectorXd& c, const Eigen::VectorXd& h, const Eigen::MatrixXd& w,
                      Eigen::Ref<Eigen::VectorXd> out) noexcept {
  s = std::clamp(s, 0.0, 1.0);
  double max_exponent = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    max_exponent = std::max(max_exponent, -h[i] * (s - c[i]) * (s - c[i]));
  }
  out.setZero();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    const double psi = std::exp(-h[i] * (s - c[i]) * (s - c[i]) - max_exponent);
    sum += psi;
    out += psi * w.row(i).transpose();
  }
  out *= s / sum;
}

}  // namespace

Dmp::Dmp(int dimensions, const DmpParameters& parameters) : params_(parameters) {
  if (dimensions < 1) fail("dimensions", "must be >= 1, got " + std::to_string(dimensions));
  if (!std::isfinite(params_.K) || params_.K <= 0.0) fail("DmpParameters.K", "must be finite and > 0");
  if (!std::isfinite(params_.D) || params_.D < 0.0) fail("DmpParameters.D", "must be finite and >= 0");
  if (!std::isfinite(params_.alpha) || params_.alpha <= 0.0) fail("DmpParameters.alpha", "must be finite and > 0");
  const int n = params_.basis_functions;
  if (n < 1 || n > kDmpMaxBasisFunctions) {
    fail("DmpParameters.basis_functions",
         "must be from 1 to " + std::to_string(kDmpMaxBasisFunctions) + ", got " + std::to_string(n));
  }

  // Stability of semi-implicit Euler on (v, x - g) (header notes): h D < 2
  // and h^2 K + 2 h D < 4, i.e. h below the positive root
  // (-2 D + sqrt(4 D^2 + 16 K)) / (2 K) = (sqrt(D^2 + 4 K) - D) / K.
  double stable = (std::sqrt(params_.D * params_.D + 4.0 * params_.K) - params_.D) / params_.K;
  if (params_.D > 0.0) stable = std::min(stable, 2.0 / params_.D);
  max_substep_ = kSubstepFractionOfStabilityBound * stable;
  if (!(max_substep_ > 0.0) || !std::isfinite(max_substep_)) {
    fail("DmpParameters.K",
         "and D give no stable step (K = " + std::to_string(params_.K) + ", D = " + std::to_string(params_.D) + ")");
  }

  c_.resize(n);
  h_.resize(n);
  if (n == 1) {
    c_[0] = std::exp(-params_.alpha / 2.0);
    const double span = 1.0 - std::exp(-params_.alpha);
    h_[0] = kHalfHeightWidthFactor / (span * span);
  } else {
    for (int i = 0; i < n; ++i) c_[i] = std::exp(-params_.alpha * i / (n - 1));
    for (int i = 0; i < n; ++i) {
      const double spacing = i + 1 < n ? c_[i] - c_[i + 1] : c_[i - 1] - c_[i];
      h_[i] = kHalfHeightWidthFactor / (spacing * spacing);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!(c_[i] > 0.0) || !std::isfinite(h_[i])) {
      fail("DmpParameters.alpha",
           "is too large for DmpParameters.basis_functions = " + std::to_string(n) + ": the basis centres underflow");
    }
  }

  w_ = Eigen::MatrixXd::Zero(n, dimensions);
  x_ = Eigen::VectorXd::Zero(dimensions);
  v_ = Eigen::VectorXd::Zero(dimensions);
  xdot_ = Eigen::VectorXd::Zero(dimensions);
  x0_ = Eigen::VectorXd::Zero(dimensions);
  g_ = Eigen::VectorXd::Zero(dimensions);
  f_ = Eigen::VectorXd::Zero(dimensions);
  v_next_ = Eigen::VectorXd::Zero(dimensions);
  x_next_ = Eigen::VectorXd::Zero(dimensions);
  zero_ = Eigen::VectorXd::Zero(dimensions);
}

void Dmp::learn(const Eigen::MatrixXd& positions, double dt) {
  const Eigen::Index samples = positions.rows();
  const Eigen::Index dims = x_.size();
  if (samples < 3) fail("positions", "needs at least 3 samples (rows), got " + std::to_string(samples));
  if (positions.cols() != dims) {
    fail("positions", "has " + std::to_string(positions.cols()) + " columns, expected " + std::to_string(dims));
  }
  if (!positions.allFinite()) fail("positions", "has a non-finite entry");
  if (!std::isfinite(dt) || dt <= 0.0) fail("dt", "must be finite and > 0");
  const double tau = static_cast<double>(samples - 1) * dt;
  if (!std::isfinite(tau)) fail("dt", "gives a non-finite duration");

  // Finite differences (see the header).
  const Eigen::Index last = samples - 1;
  Eigen::MatrixXd xd(samples, dims);
  Eigen::MatrixXd xdd(samples, dims);
  for (Eigen::Index k = 1; k < last; ++k) {
    xd.row(k) = (positions.row(k + 1) - positions.row(k - 1)) / (2.0 * dt);
    xdd.row(k) = (positions.row(k + 1) - 2.0 * positions.row(k) + positions.row(k - 1)) / (dt * dt);
  }
  xd.row(0) = (-3.0 * positions.row(0) + 4.0 * positions.row(1) - positions.row(2)) / (2.0 * dt);
  xd.row(last) = (3.0 * positions.row(last) - 4.0 * positions.row(last - 1) + positions.row(last - 2)) / (2.0 * dt);
  xdd.row(0) = xdd.row(1);
  xdd.row(last) = xdd.row(last - 1);

  const Eigen::VectorXd x0 = positions.row(0).transpose();
  const Eigen::VectorXd g = positions.row(last).transpose();
  const double K = params_.K;
  const double D = params_.D;

  // Target forcing, from eq. 6 with p = 0, v = tau x', tau v' = tau^2 x'':
  //   tau^2 x'' = K (g - x) - D tau x' - K (g - x0) s + K f
  //   => f = (tau^2 x'' - K (g - x) + D tau x') / K + (g - x0) s.
  Eigen::VectorXd s(samples);
  Eigen::MatrixXd f_target(samples, dims);
  for (Eigen::Index k = 0; k < samples; ++k) {
    s[k] = std::exp(-params_.alpha * (static_cast<double>(k) * dt) / tau);
    f_target.row(k) = (tau * tau * xdd.row(k) - K * (g.transpose() - positions.row(k)) + D * tau * xd.row(k)) / K +
                      (g - x0).transpose() * s[k];
  }

  // Locally weighted regression per basis; psi is scaled by exp(-max
  // exponent) over the samples, which cancels in the ratio and keeps the
  // denominator from underflowing for a narrow basis.
  Eigen::VectorXd psi(samples);
  for (Eigen::Index i = 0; i < c_.size(); ++i) {
    double max_exponent = -std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < samples; ++k) {
      max_exponent = std::max(max_exponent, -h_[i] * (s[k] - c_[i]) * (s[k] - c_[i]));
    }
    for (Eigen::Index k = 0; k < samples; ++k) {
      psi[k] = std::exp(-h_[i] * (s[k] - c_[i]) * (s[k] - c_[i]) - max_exponent);
    }
    const double denominator = (s.array().square() * psi.array()).sum();
    for (Eigen::Index d = 0; d < dims; ++d) {
      const double numerator = (s.array() * psi.array() * f_target.col(d).array()).sum();
      w_(i, d) = denominator > 0.0 ? numerator / denominator : 0.0;
    }
  }

  tau_ = tau;
  reset(x0, g);
}

void Dmp::reset(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::Ref<const Eigen::VectorXd>& goal) {
  require_finite_vector(x0, x_.size(), "x0");
  require_finite_vector(goal, x_.size(), "goal");
  x0_ = x0;
  g_ = goal;
  x_ = x0;
  v_.setZero();
  xdot_.setZero();
  s_ = 1.0;
}

bool Dmp::set_goal(const Eigen::Ref<const Eigen::VectorXd>& goal) noexcept {
  if (goal.size() != g_.size() || !goal.allFinite()) return false;
  g_ = goal;
  return true;
}

bool Dmp::step(double dt, const Eigen::Ref<const Eigen::VectorXd>& coupling) noexcept {
  if (!std::isfinite(dt) || dt <= 0.0) return false;
  if (coupling.size() != x_.size() || !coupling.allFinite()) return false;
  const double h_total = dt / tau_;
  // Sub-steps of at most max_substep_ (header notes); ceil of a finite ratio
  // compared before the cast, so a huge dt cannot overflow the int.
  const double substeps = std::ceil(h_total / max_substep_);
  if (!(substeps <= kDmpMaxSubsteps)) return false;
  const int n = std::max(1, static_cast<int>(substeps));
  const double h = h_total / n;
  const double K = params_.K;
  const double decay = std::exp(-params_.alpha * h);
  // Into scratch first: a step that would overflow is refused whole.
  v_next_ = v_;
  x_next_ = x_;
  double s = s_;
  for (int i = 0; i < n; ++i) {
    evaluate_forcing(s, c_, h_, w_, f_);
    v_next_ += h * (K * (g_ - x_next_) - params_.D * v_next_ - (K * s) * (g_ - x0_) + K * f_ + coupling);
    x_next_ += h * v_next_;
    if (!v_next_.allFinite() || !x_next_.allFinite()) return false;
    s *= decay;
  }
  f_ = v_next_ / tau_;  // the new x'
  if (!f_.allFinite()) return false;
  v_ = v_next_;
  x_ = x_next_;
  xdot_ = f_;
  s_ = s;
  return true;
}

bool Dmp::step(double dt) noexcept { return step(dt, zero_); }

void Dmp::set_tau(double tau) {
  if (!std::isfinite(tau) || tau <= 0.0) fail("tau", "must be finite and > 0");
  if (!(tau * xdot_).allFinite()) fail("tau", "overflows the scaled velocity tau x'");
  tau_ = tau;
  v_ = tau_ * xdot_;
}

Eigen::VectorXd Dmp::forcing(double s) const {
  Eigen::VectorXd out(x_.size());
  if (!forcing(s, out)) out.setConstant(std::numeric_limits<double>::quiet_NaN());
  return out;
}

bool Dmp::forcing(double s, Eigen::Ref<Eigen::VectorXd> out) const noexcept {
  if (!std::isfinite(s) || out.size() != x_.size()) return false;
  evaluate_forcing(s, c_, h_, w_, out);
  return true;
}

bool Dmp::converged(double tolerance) const noexcept { return (g_ - x_).norm() <= tolerance && v_.norm() <= tolerance; }

}  // namespace clearance
