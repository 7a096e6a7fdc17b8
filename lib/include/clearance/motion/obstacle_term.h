#pragma once
// The obstacle coupling term of Hoffmann, Pastor, Park and Schaal, ICRA 2009,
// eq. 7-8, for one obstacle and one point of the robot (the caller sums over
// obstacles and adds the sum as p in the Dmp's eq. 6, motion/dmp.h):
//
//   p(x, v) = g(d) gamma R v phi exp(-beta phi)
//
//   phi = angle between (o - x) and v, in [0, pi]
//   R   = rotation by +pi/2 about r = (o - x) x v
//   g   = the gate below (an extension; the paper has g = 1)
//
// Since r is perpendicular to v, R v = r_hat x v: the term is perpendicular to
// v, of length g gamma |v| phi exp(-beta phi), and turns v away from the
// obstacle (for v = +x and the obstacle ahead on the +y side, p is along -y).
// It is largest at phi = 1 / beta, small for an obstacle behind (phi > pi/2)
// and 0 for one dead ahead (phi = 0).
//
// Units and frames. x and o in m, in the world frame W; v in any unit (the
// Dmp's scaled velocity v = tau x', in m); p has the unit of gamma v. gamma is
// dimensionless when v is the Dmp's v and p is added as in eq. 6 (both sides
// then in m; read as 1/s when tau is a ratio to 1 s and v is in m/s), beta is
// per radian, influence_distance in m.
//
// Gate (extension a). g(d) = 1 for d <= 0, (1 + cos(pi d / d0)) / 2 for
// 0 < d < d0, 0 for d >= d0 = influence_distance: C^1 (its slope is 0 at both
// ends) and monotone, so far obstacles do not steer. d = +inf (the monitor's
// "no pair") gives 0. influence_distance <= 0 disables the gate (the paper's
// form; `distance` is then unused).
//
// Direction to the obstacle. Only the direction of o - x is used. o is the
// obstacle's closest point to the robot; when the robot penetrates
// (distance < 0) that point lies behind the robot's surface and o - x may
// point the wrong way: pass a point along the monitor's normal from the
// robot to the obstacle instead (o = x + n_AB_W).
//
// Degenerate inputs (extension b), each with its answer:
//   - |v| <= kObstacleTermMinSpeed: p = 0 (no direction to steer);
//   - o = x exactly: p = 0 (no direction to the obstacle);
//   - v parallel to o - x (|o_hat x v_hat| <= kObstacleTermParallelSine):
//     phi = 0 (head-on) gives p = 0 since phi exp(-beta phi) = 0; phi = pi
//     (moving straight away) uses the rotation axis r_hat = the unit vector
//     perpendicular to v closest to world +z, normalise(z - (z . v_hat) v_hat),
//     or world +x when v is parallel to z (|v_hat_z| >= 1 - kObstacleTermParallelSine);
//     the same fallback serves phi near 0, where the term is below
//     gamma |v| kObstacleTermParallelSine anyway.
//   - phi is atan2(|o_hat x v_hat|, o_hat . v_hat) (extension c): defined for
//     every input and accurate near 0 and pi, where acos of a clamped cosine
//     loses half the digits.
//   - Huge finite inputs: directions are formed from scaled vectors, and the
//     length is clamped to the largest double, so p stays finite.
//   - A NaN in any input, or an infinite x, v or o, gives NaN entries (loud;
//     Dmp::step refuses a non-finite coupling).
//
// Real time: noexcept, allocation-free.

#include <Eigen/Core>

namespace clearance {

/// Speeds (unit of v) at or below this give p = 0: 1e-9 m per tau is below
/// any motion the term could steer, and the term is below gamma 1e-9 there.
inline constexpr double kObstacleTermMinSpeed = 1e-9;
/// Sine of the angle between o - x and v below which they count as
/// parallel: the cross product's direction then carries fewer than ~7
/// correct digits.
inline constexpr double kObstacleTermParallelSine = 1e-9;

struct ObstacleTermParameters {
  /// Gain gamma (dimensionless with the Dmp's v, see the header), >= 0.
  double gamma = 1000.0;
  /// Angular decay beta (1/rad), >= 0: the term peaks at phi = 1 / beta.
  double beta = 20.0 / 3.14159265358979323846;
  /// Gate distance d0 (m): no steering at distances >= d0; <= 0 disables the gate.
  double influence_distance = 0.3;
};

/// Throws std::invalid_argument naming the field for gamma or beta negative
/// or non-finite, or a non-finite influence_distance. obstacle_term() itself
/// does not check its parameters.
void validate(const ObstacleTermParameters& params);

/// The gate g(d) above, in [0, 1]; 1 for every d when influence_distance <= 0.
/// NaN for a NaN distance with the gate on.
double obstacle_gate(double distance, double influence_distance) noexcept;

/// The per-obstacle coupling term p (unit of gamma v, frame W).
/// @param x         robot point (m, W)
/// @param v         its velocity (the Dmp's scaled velocity, W)
/// @param o         the obstacle's closest point to the robot (m, W), not its centre
/// @param distance  signed distance (m) between robot body and obstacle, from the monitor
Eigen::Vector3d obstacle_term(const Eigen::Vector3d& x, const Eigen::Vector3d& v, const Eigen::Vector3d& o,
                              double distance, const ObstacleTermParameters& params) noexcept;

}  // namespace clearance
