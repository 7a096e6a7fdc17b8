// The obstacle coupling term (Hoffmann et al. 2009, eq. 7-8) against hand
// algebra: the 45-degree case, the closed form of its direction,
// (r_hat x v) = -(a_hat - (a_hat . v_hat) v_hat) / sin(phi) for a_hat = the
// unit vector to the obstacle, the rotation it stands for, the gate, every
// documented degenerate input, and a point Dmp steered around an obstacle.

#include "clearance/motion/obstacle_term.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "clearance/motion/dmp.h"
#include "support/allocation_counter.h"  // this executable's one inclusion
#include "support/expect_throw_naming.h"

namespace clearance {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
// Double rounding of a handful of products and a normalisation.
constexpr double kRoundingTolerance = 1e-12;

ObstacleTermParameters ungated() {
  ObstacleTermParameters p;
  p.influence_distance = 0.0;
  return p;
}

// |p| for the paper's form: gamma |v| phi exp(-beta phi).
double paper_length(const ObstacleTermParameters& p, double speed, double phi) {
  return p.gamma * speed * phi * std::exp(-p.beta * phi);
}

TEST(ObstacleTerm, FortyFiveDegreesHandCase) {
  const ObstacleTermParameters params;  // gamma 1000, beta 20 / pi, d0 0.3
  const Vector3d x(0.2, -0.1, 0.4);
  const Vector3d v(2.0, 0.0, 0.0);
  const double d = 0.1;
  const Vector3d o = x + d * Vector3d(1.0, 1.0, 0.0) / std::sqrt(2.0);
  // phi = pi/4; r = (o - x) x v is along -z; r_hat x v = -z x (2 x) = -2 y.
  // Gate at d = 0.1 = d0 / 3: (1 + cos(pi / 3)) / 2 = 3/4.
  // beta phi = (20 / pi)(pi / 4) = 5.
  const double length = 1000.0 * 2.0 * (kPi / 4.0) * std::exp(-5.0) * 0.75;
  const Vector3d p = obstacle_term(x, v, o, d, params);
  EXPECT_LE((p - Vector3d(0.0, -length, 0.0)).norm(), kRoundingTolerance * length) << p.transpose();
  // At contact the gate is 1.
  const Vector3d p0 = obstacle_term(x, v, o, 0.0, params);
  EXPECT_NEAR(p0.y(), -length / 0.75, kRoundingTolerance * length);
}

TEST(ObstacleTerm, ObstacleBehindGivesASmallTerm) {
  const ObstacleTermParameters params = ungated();
  const Vector3d x = Vector3d::Zero();
  const Vector3d v(1.0, 0.0, 0.0);
  // o - x = (-1, 1, 0): phi = 3 pi / 4, r along -z, p along -y.
  const Vector3d behind = obstacle_term(x, v, Vector3d(-1.0, 1.0, 0.0), 1.0, params);
  EXPECT_NEAR(behind.y(), -paper_length(params, 1.0, 3.0 * kPi / 4.0), 1e-15);
  EXPECT_NEAR(behind.x(), 0.0, 1e-18);
  const double peak = paper_length(params, 1.0, 1.0 / params.beta);
  EXPECT_LT(behind.norm(), 1e-4 * peak);
}

// d/dphi (phi exp(-beta phi)) = 0 at phi = 1 / beta.
TEST(ObstacleTerm, LargestAtOneOverBeta) {
  const ObstacleTermParameters params = ungated();
  const Vector3d v(0.0, 1.0, 0.0);
  double best_phi = 0.0;
  double best = 0.0;
  for (int i = 1; i < 20000; ++i) {
    const double phi = kPi * i / 20000.0;
    const Vector3d a(std::sin(phi), std::cos(phi), 0.0);  // angle phi from v
    const double length = obstacle_term(Vector3d::Zero(), v, a, 0.0, params).norm();
    if (length > best) {
      best = length;
      best_phi = phi;
    }
  }
  EXPECT_NEAR(best_phi, 1.0 / params.beta, kPi / 20000.0);
  EXPECT_NEAR(best, paper_length(params, 1.0, 1.0 / params.beta), 1e-6 * best);
}

// Over random inputs: p is perpendicular to v, has the paper's length (phi
// from acos of the normalised dot, a second route), is the rotation of v by
// +pi/2 about r (Eigen's AngleAxis, a third), points along
// -(a_hat - (a_hat . v_hat) v_hat), so never towards the obstacle, and turns
// with a rigid motion of the scene.
TEST(ObstacleTerm, RandomInputsProperties) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n;
  const ObstacleTermParameters params = ungated();
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3d x(n(rng), n(rng), n(rng));
    const Vector3d v = std::exp(n(rng)) * Vector3d(n(rng), n(rng), n(rng));
    const Vector3d o = x + std::exp(n(rng)) * Vector3d(n(rng), n(rng), n(rng));
    const Vector3d a_hat = (o - x).normalized();
    const Vector3d v_hat = v.normalized();
    const double cosine = a_hat.dot(v_hat);
    if (std::abs(cosine) > 0.999) continue;  // keep away from the degenerate fallback
    const double phi = std::acos(cosine);
    const Vector3d p = obstacle_term(x, v, o, 0.0, params);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double length = paper_length(params, v.norm(), phi);
    EXPECT_NEAR(p.norm(), length, 1e-9 * length + 1e-300);
    EXPECT_LE(std::abs(p.dot(v_hat)), 1e-12 * length + 1e-300);
    EXPECT_LE(p.dot(a_hat), 0.0);
    const Vector3d away = -(a_hat - cosine * v_hat).normalized();
    EXPECT_LE((p - length * away).norm(), 1e-9 * length + 1e-300);
    const Vector3d r_hat = (o - x).cross(v).normalized();
    const Vector3d rotated = Eigen::AngleAxisd(kPi / 2.0, r_hat) * v;
    EXPECT_LE((p - paper_length(params, 1.0, phi) * rotated).norm(), 1e-9 * length + 1e-300);

    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    X.translation() = Vector3d(n(rng), n(rng), n(rng));
    const Vector3d p_moved = obstacle_term(X * x, X.linear() * v, X * o, 0.0, params);
    EXPECT_LE((p_moved - X.linear() * p).norm(), 1e-9 * length + 1e-300);
  }
}

TEST(ObstacleTerm, Gate) {
  const double d0 = 0.3;
  EXPECT_EQ(obstacle_gate(0.0, d0), 1.0);
  EXPECT_EQ(obstacle_gate(-0.5, d0), 1.0);
  EXPECT_EQ(obstacle_gate(-std::numeric_limits<double>::infinity(), d0), 1.0);
  EXPECT_EQ(obstacle_gate(d0, d0), 0.0);
  EXPECT_EQ(obstacle_gate(1.0, d0), 0.0);
  EXPECT_EQ(obstacle_gate(std::numeric_limits<double>::infinity(), d0), 0.0);
  EXPECT_NEAR(obstacle_gate(d0 / 2.0, d0), 0.5, 1e-15);
  EXPECT_NEAR(obstacle_gate(d0 / 3.0, d0), 0.75, 1e-15);  // (1 + cos(pi / 3)) / 2
  double previous = 1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double g = obstacle_gate(d0 * i / 1000.0, d0);
    EXPECT_LE(g, previous);
    previous = g;
  }
  // C^1: the one-sided slopes at both ends are 0 (g = 1 - (pi d / 2 d0)^2 / 2 + ...).
  const double e = 1e-6;
  EXPECT_NEAR((obstacle_gate(e, d0) - 1.0) / e, 0.0, 1e-4);
  EXPECT_NEAR(obstacle_gate(d0 - e, d0) / e, 0.0, 1e-4);
  // Disabled.
  EXPECT_EQ(obstacle_gate(5.0, 0.0), 1.0);
  EXPECT_EQ(obstacle_gate(5.0, -1.0), 1.0);
  EXPECT_TRUE(std::isnan(obstacle_gate(NAN, d0)));

  // Through the term: nothing beyond d0 or for "no pair" (+inf).
  const ObstacleTermParameters params;
  const Vector3d v(1.0, 0.0, 0.0);
  const Vector3d o(1.0, 1.0, 0.0);
  EXPECT_EQ(obstacle_term(Vector3d::Zero(), v, o, 0.31, params), Vector3d::Zero());
  EXPECT_EQ(obstacle_term(Vector3d::Zero(), v, o, std::numeric_limits<double>::infinity(), params), Vector3d::Zero());
  EXPECT_EQ(obstacle_term(Vector3d::Zero(), v, o, 0.31, ungated()), obstacle_term(Vector3d::Zero(), v, o, 0.0, params));
}

TEST(ObstacleTerm, DegenerateInputs) {
  const ObstacleTermParameters params = ungated();
  const Vector3d x(0.3, 0.2, 0.1);
  const Vector3d a(1.0, 0.5, -0.2);
  // No speed: zero; tiny speeds below the threshold: zero.
  EXPECT_EQ(obstacle_term(x, Vector3d::Zero(), x + a, 0.0, params), Vector3d::Zero());
  EXPECT_EQ(obstacle_term(x, Vector3d(1e-300, 0.0, 0.0), x + a, 0.0, params), Vector3d::Zero());
  EXPECT_EQ(obstacle_term(x, Vector3d(0.0, 0.5e-9, 0.5e-9), x + a, 0.0, params), Vector3d::Zero());
  EXPECT_NE(obstacle_term(x, Vector3d(0.0, 2e-9, 0.0), x + a, 0.0, params), Vector3d::Zero());
  // Coincident points: zero.
  EXPECT_EQ(obstacle_term(x, Vector3d(1.0, 0.0, 0.0), x, 0.0, params), Vector3d::Zero());
  // Head-on: phi = 0, so phi exp(-beta phi) = 0.
  EXPECT_EQ(obstacle_term(x, Vector3d(1.0, 0.0, 0.0), x + Vector3d(2.0, 0.0, 0.0), 0.0, params), Vector3d::Zero());
  EXPECT_EQ(obstacle_term(x, Vector3d(0.0, 0.0, -3.0), x + Vector3d(0.0, 0.0, -0.1), 0.0, params), Vector3d::Zero());
  // Exactly opposite: phi = pi; fallback axis z - (z . v_hat) v_hat = z for
  // v = x, so p along z x x = +y.
  const double opposite = paper_length(params, 1.0, kPi);
  Vector3d p = obstacle_term(x, Vector3d(1.0, 0.0, 0.0), x - a.norm() * Vector3d::UnitX(), 0.0, params);
  EXPECT_LE((p - opposite * Vector3d::UnitY()).norm(), kRoundingTolerance * opposite) << p.transpose();
  // v along z: fallback axis x, p along x x z = -y, length for |v| = 2.
  p = obstacle_term(x, Vector3d(0.0, 0.0, 2.0), x + Vector3d(0.0, 0.0, -1.0), 0.0, params);
  EXPECT_LE((p + 2.0 * opposite * Vector3d::UnitY()).norm(), kRoundingTolerance * opposite) << p.transpose();
  // v = (1, 0, 1) / sqrt 2, obstacle behind: axis normalise(z - v_hat / sqrt 2)
  // = (-1, 0, 1) / sqrt 2, p along axis x v_hat = (0, 1, 0).
  p = obstacle_term(x, Vector3d(1.0, 0.0, 1.0), x - Vector3d(1.0, 0.0, 1.0), 0.0, params);
  EXPECT_LE((p - std::sqrt(2.0) * opposite * Vector3d::UnitY()).norm(), 1e-9 * opposite) << p.transpose();
}

TEST(ObstacleTerm, HugeAndTinyValuesStayFinite) {
  const ObstacleTermParameters params = ungated();
  const double big = 1.5e308;
  struct Case {
    const char* name;
    Vector3d x, v, o;
  };
  const Case cases[] = {
      {"points whose difference overflows", Vector3d(-big, 0, 0), Vector3d(1, 0.3, 0), Vector3d(big, big, 0)},
      {"speed whose norm overflows", Vector3d::Zero(), Vector3d(big, big, big), Vector3d(0, 1, 0)},
      {"tiny offset", Vector3d::Zero(), Vector3d(1, 0, 0), Vector3d(1e-300, 1e-300, 0)},
      {"tiny speed above threshold", Vector3d::Zero(), Vector3d(1e-8, 0, 0), Vector3d(1e-300, 1e-300, 0)},
      {"huge everything", Vector3d(big, -big, big), Vector3d(-big, big, big), Vector3d(-big, -big, -big)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Vector3d p = obstacle_term(c.x, c.v, c.o, 0.0, params);
    EXPECT_TRUE(p.allFinite()) << p.transpose();
    const Vector3d v_hat = (c.v / c.v.cwiseAbs().maxCoeff()).normalized();
    EXPECT_LE(std::abs((p / std::max(1.0, p.cwiseAbs().maxCoeff())).dot(v_hat)), 1e-12);
  }
  // The tiny offset at 45 degrees: the hand case, at any scale.
  const Vector3d p = obstacle_term(Vector3d::Zero(), Vector3d(1, 0, 0), Vector3d(1e-300, 1e-300, 0), 0.0, params);
  EXPECT_NEAR(p.y(), -paper_length(params, 1.0, kPi / 4.0), 1e-12);
  // NaN in, NaN out (loud); Dmp::step refuses it.
  EXPECT_TRUE(obstacle_term(Vector3d(NAN, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), 0.0, params).hasNaN());
  EXPECT_TRUE(obstacle_term(Vector3d::Zero(), Vector3d(1, 0, 0), Vector3d(0, 1, 0), NAN, params).hasNaN());
  EXPECT_TRUE(obstacle_term(Vector3d::Zero(), Vector3d(INFINITY, 0, 0), Vector3d(0, 1, 0), 0.0, params).hasNaN());
}

TEST(ObstacleTerm, ValidateNamesTheField) {
  using testing::expect_throw_naming;
  using E = std::invalid_argument;
  ObstacleTermParameters p;
  EXPECT_NO_THROW(validate(p));
  p.gamma = -1.0;
  expect_throw_naming<E>([&] { validate(p); }, {"gamma"});
  p = {};
  p.beta = NAN;
  expect_throw_naming<E>([&] { validate(p); }, {"beta"});
  p = {};
  p.influence_distance = INFINITY;
  expect_throw_naming<E>([&] { validate(p); }, {"influence_distance"});
  p = {};
  p.influence_distance = -1.0;  // disables the gate: valid
  EXPECT_NO_THROW(validate(p));
}

TEST(ObstacleTerm, DoesNotAllocate) {
  const ObstacleTermParameters params;
  double sink = 0.0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (int i = 0; i < 1000; ++i) {
    sink += obstacle_term(Vector3d(0, 0, 0), Vector3d(1, 0.01 * i, 0), Vector3d(1, 1, 0), 0.001 * i, params).y();
  }
  testing::g_counting = false;
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(testing::g_allocations.load(), 0);
}

// The paper's avoidance experiment in miniature: a point Dmp learned from a
// straight minimum-jerk demonstration (0,0,0) -> (1,0,0) meets a spherical
// obstacle of radius 0.05 at (0.5, 0.01, 0), just off its line.
struct AvoidanceRun {
  double min_distance = std::numeric_limits<double>::infinity();  // m
  double goal_miss = 0.0;                                         // m
  double max_lateral = 0.0;                                       // m, off the x axis
};

AvoidanceRun run_avoidance(const ObstacleTermParameters& params) {
  const double T = 1.0;
  const double dt = 1e-3;
  const int samples = 1001;
  Eigen::MatrixXd demo = Eigen::MatrixXd::Zero(samples, 3);
  for (int k = 0; k < samples; ++k) {
    const double s = k * dt / T;
    demo(k, 0) = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  }
  Dmp dmp(3);
  dmp.learn(demo, dt);
  const Vector3d centre(0.5, 0.01, 0.0);
  const double radius = 0.05;
  Eigen::VectorXd coupling(3);
  AvoidanceRun run;
  for (int k = 0; k < 2500; ++k) {  // 2.5 tau
    const Vector3d x = dmp.position();
    const Vector3d v = dmp.scaled_velocity();
    const double to_centre = (x - centre).norm();
    const double distance = to_centre - radius;
    run.min_distance = std::min(run.min_distance, distance);
    run.max_lateral = std::max(run.max_lateral, x.tail<2>().norm());
    // Closest surface point; inside, the centre (still towards the obstacle).
    const Vector3d o = distance > 0.0 ? Vector3d(centre + radius * (x - centre) / to_centre) : centre;
    coupling = obstacle_term(x, v, o, distance, params);
    EXPECT_TRUE(dmp.step(dt, coupling));
  }
  run.goal_miss = (dmp.position() - Vector3d(1.0, 0.0, 0.0)).norm();
  return run;
}

TEST(ObstacleTerm, DmpAvoidsAPointObstacle) {
  ObstacleTermParameters off;
  off.gamma = 0.0;
  const AvoidanceRun without = run_avoidance(off);
  const ObstacleTermParameters on;  // the paper's gamma = 1000, beta = 20 / pi; gate d0 = 0.3 m
  const AvoidanceRun with = run_avoidance(on);
  const AvoidanceRun paper = run_avoidance(ungated());  // no gate, as in the paper
  std::printf("[ figure ] without the term: min distance %.4f m, goal miss %.2e m\n", without.min_distance,
              without.goal_miss);
  for (const auto& [name, run] : {std::pair{"gated (d0 0.3 m)", with}, std::pair{"ungated", paper}}) {
    std::printf("[ figure ] %s, gamma 1000, beta 20/pi: min distance %.4f m, max off-line %.4f m, goal miss %.2e m\n",
                name, run.min_distance, run.max_lateral, run.goal_miss);
    EXPECT_GT(run.min_distance, 0.0) << name;
    EXPECT_LT(run.goal_miss, 0.01) << name;
  }
  EXPECT_LT(without.min_distance, 0.0);  // the straight path passes 0.01 m from the centre
}

}  // namespace
}  // namespace clearance
