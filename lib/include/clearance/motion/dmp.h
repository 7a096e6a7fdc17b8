#pragma once
// A discrete dynamic movement primitive (DMP) in the form of Hoffmann, Pastor,
// Park and Schaal, "Biologically-inspired dynamical systems for movement
// generation: automatic real-time goal adaptation and obstacle avoidance",
// ICRA 2009, eq. 6, one transformation system per dimension sharing one phase:
//
//   tau v' = K (g - x) - D v - K (g - x0) s + K f(s) + p      (transformation)
//   tau x' = v
//   tau s' = -alpha s,   s(0) = 1,  so s(t) = exp(-alpha t / tau)  (canonical)
//
//   f(s) = sum_i psi_i(s) w_i s / sum_i psi_i(s),  psi_i(s) = exp(-h_i (s - c_i)^2)
//
// The -K (g - x0) s term cancels the spring's pull at the start, so the motion
// starts softly, and f is not scaled by (g - x0) as in Ijspeert's form, so a
// goal near or across the start neither shrinks nor mirrors the learned
// shape: it generalises to a new x0 and g (reset()) and to a goal moved
// during the motion (set_goal()). f and the s term vanish with s, so x -> g.
//
// Units. tau in s; x, x0, g in the caller's unit (m for points, rad for
// joints); v = tau x' is the *scaled* velocity, in the unit of x (m/s times s).
// K, D and alpha are dimensionless: in physical time the system reads
//   x'' = (K / tau^2)(g - x) - (D / tau) x' + ...,
// so the stiffness is K / tau^2 (1/s^2) and the damping D / tau (1/s); with
// tau read as a ratio to 1 s, K is 1/s^2 and D is 1/s. The coupling p has the
// unit of K (g - x) (m): it adds p / tau^2 to the physical acceleration x''.
// A Cartesian obstacle term for p is in motion/obstacle_term.h.
//
// Basis functions. Centres are spaced evenly in time over the demonstration,
//   c_i = exp(-alpha i / (N - 1)),  i = 0 .. N-1  (c_0 = 1, c_{N-1} = exp(-alpha)),
// and each width makes neighbouring Gaussians cross at half height,
//   h_i = 4 ln 2 / (c_{i+1} - c_i)^2   (the last one uses the spacing before it).
// N = 1: one centre c_0 = exp(-alpha / 2) with h_0 = 4 ln 2 / (1 - exp(-alpha))^2.
// f is evaluated with the exponents shifted by their maximum (the normalised
// ratio is unchanged), so sum_i psi_i >= 1 and f is never 0/0.
//
// Integrator (step): semi-implicit (symplectic) Euler in the scaled time
// dt / tau, then the exact exponential for the phase:
//   v += dt/tau (K (g - x) - D v - K (g - x0) s + K f(s) + p)   with s before the step
//   x += dt/tau v                                               with the new v
//   s *= exp(-alpha dt / tau)
// It is first order in h = dt / tau. Its step matrix on (v, x - g) has
// determinant 1 - h D and trace 2 - h D - h^2 K, so it is stable for
// h D < 2 and h^2 K + 2 h D < 4: with critical damping h sqrt(K) < 2 (sqrt 2 - 1),
// h < 0.067 for the defaults. Accuracy wants h of 0.001 to 0.01.
// Outside the bound step() sub-steps rather than oscillate: a step whose
// h exceeds max_substep() (half the stability bound h_s, the smaller of
// 2 / D and the positive root (sqrt(D^2 + 4 K) - D) / K of h^2 K + 2 h D = 4)
// is taken as n = ceil(h / max_substep()) equal sub-steps of the same
// integrator, the forcing re-evaluated at each sub-step's phase and the
// coupling p held. More than kDmpMaxSubsteps sub-steps (dt > 1000
// max_substep() tau, a caller's unit error) is refused: step() returns false.
//
// State. A fresh Dmp has zero weights, tau = 1 s, x = x0 = g = 0, v = 0, s = 1:
// without learn() it is the pure spring-damper with the s term.
//
// Real time: step(), set_goal(), forcing(s, out) and the accessors allocate,
// throw and lock nothing; bad input is reported by a false return. The
// constructor, learn(), reset() and set_tau() are setup: they validate and
// throw std::invalid_argument naming the field. One Dmp is one motion's state;
// use one per thread.

#include <Eigen/Core>
#include <cmath>

namespace clearance {

/// Default stiffness K, the paper's order of magnitude.
inline constexpr double kDmpDefaultStiffness = 150.0;
/// Most basis functions per dimension: learn() costs N x samples and every
/// step N exponentials, and beyond a few hundred the Gaussians are narrower
/// than a demonstration's sampling resolves; a larger N is a mistyped file.
inline constexpr int kDmpMaxBasisFunctions = 1000;
/// Most sub-steps step() takes for one dt (see the header notes): bounds its
/// time on the real-time path.
inline constexpr int kDmpMaxSubsteps = 1000;

struct DmpParameters {
  /// Stiffness K (dimensionless, see the header: K / tau^2 in 1/s^2), > 0.
  double K = kDmpDefaultStiffness;
  /// Damping D (dimensionless: D / tau in 1/s), >= 0. The default is critical
  /// damping for the default K, 2 sqrt(150) = 24.49...; set it again to
  /// 2 sqrt(K) when changing K.
  double D = 2.0 * std::sqrt(kDmpDefaultStiffness);
  /// Phase decay (dimensionless): s = exp(-alpha t / tau), so s(tau) = exp(-alpha). > 0.
  double alpha = 4.0;
  /// Number N of Gaussian basis functions per dimension, 1 to kDmpMaxBasisFunctions.
  int basis_functions = 25;
};

class Dmp {
 public:
  /// Sizes every vector and the scratch once, so that the real-time calls
  /// do not allocate.
  /// @throws std::invalid_argument naming the field: dimensions < 1, K <= 0,
  ///         D < 0, alpha <= 0, basis_functions outside [1,
  ///         kDmpMaxBasisFunctions], a non-finite value, or
  ///         alpha so large for basis_functions that the centres underflow
  ///         or a width overflows.
  Dmp(int dimensions, const DmpParameters& parameters = {});

  /// Learns the forcing term from one demonstration.
  /// @param positions  samples x dimensions, row k at time k dt (units of x)
  /// @param dt         sampling period (s), > 0
  /// Derivatives: x' by central differences inside and second-order one-sided
  /// differences at the ends, x'' by the second difference
  /// (x_{k+1} - 2 x_k + x_{k-1}) / dt^2 inside, the end rows taking their
  /// neighbour's value. Sets x0 = first row, g = last row, tau = (samples - 1) dt,
  /// and w by locally weighted regression per basis and dimension,
  ///   w_i = sum_t s_t psi_i(s_t) f_t / sum_t s_t^2 psi_i(s_t)
  /// (0 where the denominator is 0), against the target of eq. 6 with p = 0,
  ///   f_t = (tau^2 x''_t - K (g - x_t) + D tau x'_t) / K + (g - x0) s_t.
  /// Ends with reset(x0, g).
  /// @throws std::invalid_argument naming "positions" (fewer than 3 samples,
  ///         wrong column count, non-finite entry) or "dt" (<= 0, non-finite).
  void learn(const Eigen::MatrixXd& positions, double dt);

  /// Starts a new motion: x = x0, v = 0, s = 1, goal g; the weights and tau
  /// stay (eq. 6 generalises the learned shape to the new start and goal).
  /// @throws std::invalid_argument naming "x0" or "goal": size other than
  ///         dimensions(), or a non-finite entry.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::Ref<const Eigen::VectorXd>& goal);

  /// Moves the goal during the motion (x0 in the s term stays). Real time:
  /// returns false and keeps the goal for a wrong size or a non-finite entry.
  bool set_goal(const Eigen::Ref<const Eigen::VectorXd>& goal) noexcept;

  /// One step of dt (s) with coupling p (unit of K (g - x), added in eq. 6 as
  /// written above), by the integrator in the header notes, in sub-steps of
  /// at most max_substep() in h = dt / tau. Returns false and leaves the
  /// state unchanged for dt <= 0 or non-finite, p of the wrong size or
  /// non-finite, more than kDmpMaxSubsteps sub-steps, or a step whose result
  /// would overflow; so the state never turns non-finite.
  bool step(double dt, const Eigen::Ref<const Eigen::VectorXd>& coupling) noexcept;
  /// step() with p = 0.
  bool step(double dt) noexcept;

  /// Position x (unit of x).
  const Eigen::VectorXd& position() const noexcept { return x_; }
  /// Velocity x' = v / tau (unit of x per s).
  const Eigen::VectorXd& velocity() const noexcept { return xdot_; }
  /// Scaled velocity v = tau x' (unit of x); the v of eq. 6 and of the
  /// obstacle term.
  const Eigen::VectorXd& scaled_velocity() const noexcept { return v_; }
  /// Phase s in (0, 1].
  double phase() const noexcept { return s_; }
  const Eigen::VectorXd& goal() const noexcept { return g_; }
  const Eigen::VectorXd& start() const noexcept { return x0_; }
  /// Temporal scale (s): the demonstration's duration after learn().
  double tau() const noexcept { return tau_; }
  /// Changes the temporal scale (s) and keeps the physical velocity x'
  /// (v is rescaled to tau x'), so the motion does not jerk.
  /// @throws std::invalid_argument naming "tau" for tau <= 0 or non-finite.
  void set_tau(double tau);
  /// Weights w, basis_functions x dimensions.
  const Eigen::MatrixXd& weights() const noexcept { return w_; }
  /// Centres c_i and widths h_i of the basis (see the header notes).
  const Eigen::VectorXd& centres() const noexcept { return c_; }
  const Eigen::VectorXd& widths() const noexcept { return h_; }
  int dimensions() const noexcept { return static_cast<int>(x_.size()); }
  const DmpParameters& parameters() const noexcept { return params_; }
  /// The largest h = dt / tau step() integrates in one go: half the
  /// integrator's stability bound for K and D (header notes).
  double max_substep() const noexcept { return max_substep_; }

  /// f(s), one entry per dimension; s is clamped to [0, 1] (the phase's
  /// range); NaN entries for a non-finite s. Allocates the result;
  /// forcing(s, out) does not.
  Eigen::VectorXd forcing(double s) const;
  /// f(s) into out; returns false (out untouched) for non-finite s or out of
  /// the wrong size.
  bool forcing(double s, Eigen::Ref<Eigen::VectorXd> out) const noexcept;

  /// True when |g - x| <= tolerance and |v| = tau |x'| <= tolerance (the
  /// motion would cover less than tolerance in one tau at its present speed).
  bool converged(double tolerance) const noexcept;

 private:
  DmpParameters params_;
  Eigen::VectorXd c_;  // centres, N
  Eigen::VectorXd h_;  // widths, N
  Eigen::MatrixXd w_;  // weights, N x dims
  Eigen::VectorXd x_;
  Eigen::VectorXd v_;
  Eigen::VectorXd xdot_;
  Eigen::VectorXd x0_;
  Eigen::VectorXd g_;
  // Scratch for step().
  Eigen::VectorXd f_;
  Eigen::VectorXd v_next_;
  Eigen::VectorXd x_next_;
  Eigen::VectorXd zero_;
  double s_ = 1.0;
  double tau_ = 1.0;
  double max_substep_ = 0.0;
};

}  // namespace clearance
