// distance_gradient against central finite differences of the monitor's own
// class minimum, on random configurations of the dual-arm mobile manipulator
// among random spheres and capsules, for pairs of every class whose
// witnesses are unique (judged from the shapes alone, see general_position).
// Also: the base gradient of a robot-internal pair is zero, a hand-derived
// sphere case, bad input, and no allocation.

#include "clearance/monitor/gradient.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "support/allocation_counter.h"
#include "support/random_motion.h"
#include "support/robot_configurations.h"

namespace clearance {
namespace {

// Central difference step (rad or m). The error of (d(x + h) − d(x − h)) / 2h
// is h² d'''/6 (truncation) plus about 2 eps |p| / 2h (rounding of
// distances computed from poses of size |p| ~ 1 m through ~10 joints). With
// h = 1e-6: truncation ~1e-13 d''' (d''' stays below ~1e3 m/rad³ away from
// the near-parallel cases screened out), rounding ~1e-9 m/rad.
constexpr double kStep = 1e-6;
// Accepted error: 1e-6 of the gradient's largest entry (the goal), never
// below the rounding floor above.
constexpr double kRelative = 1e-6;
constexpr double kRoundingFloor = 2e-9;  // m/rad
// Pairs of one class closer than this to the reported one (m) make the class
// minimum a tie: a step of kStep moves no point of the robot by more than a
// few micrometres, so a gap of 0.1 mm keeps the same pair the minimum.
constexpr double kTieGap = 1e-4;
// Features within this angle (rad) of parallel make the witnesses
// (nearly) non-unique: the witness then moves by about kStep / angle per
// step and d''' grows like 1 / angle², so such pairs are skipped.
constexpr double kParallelAngle = 2e-2;
// Pairs this close to touching (m) are skipped: at d = 0 the kernel switches
// from the separated to the overlapping formula.
constexpr double kTouching = 1e-5;

std::string project_file(const std::string& relative) { return std::string(CLEARANCE_PROJECT_DIR) + "/" + relative; }

// A sphere or a capsule in any orientation (no boxes: their faces and edges
// are parallel to each other and to the robot's boxes too often).
Shape random_round_obstacle(std::mt19937_64& rng, const Eigen::Vector3d& centre, double half_side) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> size(0.02, 0.15);
  const Eigen::Vector3d p = centre + half_side * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) return Sphere(p, size(rng));
  const Eigen::Vector3d axis = testing::random_isometry(rng, 0.0).linear().col(0) * size(rng);
  return Capsule(p - axis, p + axis, size(rng));
}

// Unit directions whose parallelism decides uniqueness: a capsule's axis,
// a box's three face normals, a half-space's normal; none for a sphere (or a
// capsule of zero length).
struct Directions {
  std::vector<Eigen::Vector3d> axes;          // segments: degenerate when parallel to a face or a segment
  std::vector<Eigen::Vector3d> face_normals;  // boxes and half-spaces
};

Directions directions_of(const Shape& shape) {
  Directions out;
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    const Eigen::Vector3d u = c->p_WQ - c->p_WP;
    if (u.norm() > 1e-9) out.axes.push_back(u.normalized());
  } else if (const auto* b = std::get_if<Box>(&shape)) {
    for (int k = 0; k < 3; ++k) out.face_normals.push_back(b->X_WB.linear().col(k));
  } else if (const auto* h = std::get_if<Halfspace>(&shape)) {
    out.face_normals.push_back(h->n_W.normalized());
  }
  return out;
}

// Empty when the pair of shapes is in general position for a unique
// witness; otherwise why not. Independent of the gradient: only the shapes'
// directions and the sphere-in-box depths are looked at.
std::string general_position(const Shape& a, const Shape& b, double distance) {
  if (std::abs(distance) < kTouching) return "touching";
  const double sin_tol = std::sin(kParallelAngle);
  const double cos_tol = std::cos(kParallelAngle);
  const Directions da = directions_of(a);
  const Directions db = directions_of(b);
  for (const auto& [x, y] : {std::pair{&da, &db}, std::pair{&db, &da}}) {
    for (const Eigen::Vector3d& u : x->axes) {
      for (const Eigen::Vector3d& v : y->axes) {
        if (std::abs(u.dot(v)) > cos_tol) return "parallel segments";
      }
      for (const Eigen::Vector3d& n : y->face_normals) {
        if (std::abs(u.dot(n)) < sin_tol) return "segment parallel to a face";
      }
    }
  }
  for (const Eigen::Vector3d& u : da.face_normals) {
    for (const Eigen::Vector3d& v : db.face_normals) {
      const double c = std::abs(u.dot(v));
      if (c > cos_tol || c < sin_tol) return "box faces or edges parallel";
    }
  }
  // A sphere's centre inside a box, about as deep under two faces.
  for (const auto& [s, o] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    const auto* sphere = std::get_if<Sphere>(s);
    const auto* box = std::get_if<Box>(o);
    if (sphere == nullptr || box == nullptr) continue;
    const Eigen::Vector3d p_BC = box->X_WB.inverse() * sphere->p_WC;
    if ((p_BC.cwiseAbs() - box->half_extents).maxCoeff() >= 0.0) continue;
    std::array<double, 3> depth;
    for (int k = 0; k < 3; ++k) depth[static_cast<std::size_t>(k)] = box->half_extents[k] - std::abs(p_BC[k]);
    std::sort(depth.begin(), depth.end());
    if (depth[1] - depth[0] < kTieGap) return "sphere centre equally deep under two box faces";
  }
  return {};
}

const Shape& body_shape(const Monitor& m, const Body& body) {
  return body.kind == BodyKind::kLink ? m.element_shape(body.link, body.element) : m.obstacle(body.obstacle);
}

bool same_pair(const MonitorPair& x, const MonitorPair& y) {
  auto same = [](const Body& u, const Body& v) {
    return u.kind == v.kind && u.link == v.link && u.element == v.element && u.obstacle == v.obstacle;
  };
  return same(x.a, y.a) && same(x.b, y.b);
}

// Pairs of `pair_class` within kTieGap of `distance`, the reported one included.
int pairs_near(const Monitor& m, PairClass pair_class, double distance, std::vector<MonitorPair>& scratch) {
  m.pairs_within(distance + kTieGap, scratch);
  return static_cast<int>(std::count_if(scratch.begin(), scratch.end(), [&](const MonitorPair& p) {
    return p.pair_class == pair_class && p.distance() >= distance - kTieGap;
  }));
}

// The monitor's class minimum after moving q or the base; NaN if another
// pair became the minimum (the tie screening failed).
double class_distance(Monitor& m, const Eigen::VectorXd& q, const BasePose& base, const MonitorPair& expected) {
  if (m.update(q, base) != KinematicsStatus::kOk) return std::nan("");
  const MonitorPair p = m.closest(expected.pair_class);
  return same_pair(p, expected) ? p.distance() : std::nan("");
}

// Whether q[q_index] lies on the path from the root to the body's link,
// read from the model's tree.
bool moves_body(const RobotModel& model, int q_index, const Body& body) {
  if (body.kind != BodyKind::kLink) return false;
  for (int j = model.links()[static_cast<std::size_t>(body.link)].parent_joint; j >= 0;
       j = model.links()[static_cast<std::size_t>(model.joints()[static_cast<std::size_t>(j)].parent_link)]
               .parent_joint) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    if (joint.type != JointType::kFixed && joint.q_index == q_index) return true;
  }
  return false;
}

struct Scene {
  Monitor monitor;
  std::vector<ObstacleHandle> handles;
};

Scene make_scene(std::uint64_t seed, int obstacles) {
  Scene s{Monitor(load_urdf(project_file("robots/mobile_manipulator.urdf"))), {}};
  std::mt19937_64 rng(seed);
  for (int i = 0; i < obstacles; ++i) {
    s.handles.push_back(s.monitor.add_obstacle(random_round_obstacle(rng, Eigen::Vector3d(0.3, 0.0, 0.8), 1.0)));
  }
  return s;
}

void expect_near_gradient(const Eigen::VectorXd& analytic, const Eigen::VectorXd& fd, const std::string& what) {
  const double tol = std::max(kRelative * fd.cwiseAbs().maxCoeff(), kRoundingFloor);
  for (Eigen::Index i = 0; i < fd.size(); ++i) {
    EXPECT_NEAR(analytic[i], fd[i], tol) << what << ", entry " << i;
  }
}

// Every class, 60 random configurations and base poses: the gradient
// against central differences of the class minimum, entry by entry.
TEST(DistanceGradient, MatchesCentralDifferencesOfClassMinimum) {
  Scene scene = make_scene(13, 60);
  Monitor& m = scene.monitor;
  const int n = m.model().num_positions();
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<MonitorPair> near;
  std::array<int, kNumPairClasses> checked{};
  std::array<int, kNumPairClasses> penetrating{};
  int skipped = 0;
  double worst_relative = 0.0;
  Eigen::VectorXd d_dq(n);
  Eigen::VectorXd fd_q(n);
  Eigen::Vector3d d_dbase;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::VectorXd q = testing::random_q(m.model(), rng);
    const BasePose base{0.2 * unit(rng), 0.2 * unit(rng), 3.0 * unit(rng)};
    ASSERT_EQ(m.update(q, base), KinematicsStatus::kOk);
    const ClassMinimums minima = m.closest_by_class();
    for (int c = 0; c < kNumPairClasses; ++c) {
      ASSERT_EQ(m.update(q, base), KinematicsStatus::kOk);
      const MonitorPair pair = minima[static_cast<std::size_t>(c)];
      if (!pair.found()) continue;
      const std::string name = std::string("trial ") + std::to_string(trial) + ", class " +
                               pair_class_name(pair.pair_class) + ", " + m.body_name(pair.a) + " / " +
                               m.body_name(pair.b) + ", d = " + std::to_string(pair.distance());
      const std::string why = general_position(body_shape(m, pair.a), body_shape(m, pair.b), pair.distance());
      if (!why.empty() || pairs_near(m, pair.pair_class, pair.distance(), near) != 1) {
        ++skipped;
        continue;
      }
      ASSERT_TRUE(distance_gradient(m, pair, d_dq, &d_dbase)) << name;

      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd q_plus = q;
        Eigen::VectorXd q_minus = q;
        q_plus[i] += kStep;
        q_minus[i] -= kStep;
        fd_q[i] = (class_distance(m, q_plus, base, pair) - class_distance(m, q_minus, base, pair)) / (2.0 * kStep);
      }
      Eigen::Vector3d fd_base;
      for (int k = 0; k < 3; ++k) {
        BasePose plus = base;
        BasePose minus = base;
        double* plus_k = k == 0 ? &plus.x : k == 1 ? &plus.y : &plus.yaw;
        double* minus_k = k == 0 ? &minus.x : k == 1 ? &minus.y : &minus.yaw;
        *plus_k += kStep;
        *minus_k -= kStep;
        fd_base[k] = (class_distance(m, q, plus, pair) - class_distance(m, q, minus, pair)) / (2.0 * kStep);
      }
      ASSERT_TRUE(fd_q.allFinite() && fd_base.allFinite()) << name << ": another pair became the minimum";
      expect_near_gradient(d_dq, fd_q, name + ", d/dq");
      expect_near_gradient(d_dbase, fd_base, name + ", d/dbase");
      // Joints that move neither body (not between the root and either
      // link): exactly zero on both sides.
      for (int i = 0; i < n; ++i) {
        if (!moves_body(m.model(), i, pair.a) && !moves_body(m.model(), i, pair.b)) {
          EXPECT_EQ(d_dq[i], 0.0) << name << ", entry " << i;
          EXPECT_EQ(fd_q[i], 0.0) << name << ", entry " << i;
        }
      }
      const double scale = std::max(fd_q.cwiseAbs().maxCoeff(), fd_base.cwiseAbs().maxCoeff());
      worst_relative =
          std::max(worst_relative,
                   std::max((d_dq - fd_q).cwiseAbs().maxCoeff(), (d_dbase - fd_base).cwiseAbs().maxCoeff()) / scale);
      ++checked[static_cast<std::size_t>(c)];
      if (pair.distance() < 0.0) ++penetrating[static_cast<std::size_t>(c)];
    }
  }
  // The test is not empty: every class was checked several times, and
  // overlapping pairs were among them.
  for (int c = 0; c < kNumPairClasses; ++c) {
    EXPECT_GE(checked[static_cast<std::size_t>(c)], 10) << pair_class_name(static_cast<PairClass>(c));
  }
  EXPECT_GE(penetrating[static_cast<std::size_t>(PairClass::kArmObstacle)] +
                penetrating[static_cast<std::size_t>(PairClass::kBaseObstacle)],
            3);
  std::printf(
      "checked per class (self, arm_arm, arm_base, arm_obstacle, base_obstacle): %d %d %d %d %d; "
      "overlapping %d %d %d %d %d; skipped %d; worst error / largest entry %.2e\n",
      checked[0], checked[1], checked[2], checked[3], checked[4], penetrating[0], penetrating[1], penetrating[2],
      penetrating[3], penetrating[4], skipped, worst_relative);
}

// Two links of the robot: the base moves both, so the base gradient is zero
// (e_z × (p_WB − p_WA) = d e_z × n is normal to n), to rounding.
TEST(DistanceGradient, RobotPairsDoNotDependOnTheBase) {
  Scene scene = make_scene(3, 0);
  Monitor& m = scene.monitor;
  std::mt19937_64 rng(4);
  Eigen::VectorXd d_dq(m.model().num_positions());
  Eigen::Vector3d d_dbase;
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    ASSERT_EQ(m.update(testing::random_q(m.model(), rng), BasePose{0.5, -0.3, 2.0}), KinematicsStatus::kOk);
    for (PairClass c : {PairClass::kSelf, PairClass::kArmArm, PairClass::kArmBase}) {
      const MonitorPair pair = m.closest(c);
      if (!pair.found()) continue;
      ASSERT_TRUE(distance_gradient(m, pair, d_dq, &d_dbase));
      EXPECT_NEAR(d_dbase.x(), 0.0, 1e-15);
      EXPECT_NEAR(d_dbase.y(), 0.0, 1e-15);
      EXPECT_NEAR(d_dbase.z(), 0.0, 1e-12);  // m/rad: lever arms of about 1 m
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

// Hand-derived: the robot at home, base at (x, y, yaw), one small sphere
// obstacle at c whose closest pair is with link L. For an obstacle the
// gradient is nᵀ of the witness's velocity: translating the base by e_x moves
// every link by e_x, so d(d)/dx = −n_x and d(d)/dy = −n_y (b is fixed, a
// moves); yawing turns p_WA about the root's z axis: −n · (e_z × (p_WA − p_W0)).
// Moving the sphere itself (the independent side) along n by s grows the
// distance by s, the same rate as moving a by −s: checked by finite
// differences of the obstacle's position against the base x entry.
TEST(DistanceGradient, ObstacleSideHasZeroJacobian) {
  Scene scene = make_scene(1, 0);
  Monitor& m = scene.monitor;
  const ObstacleHandle h = m.add_obstacle(Sphere(Eigen::Vector3d(1.2, 0.3, 0.9), 0.05));
  const Eigen::VectorXd q = m.model().home_configuration();
  ASSERT_EQ(m.update(q, BasePose{0.1, 0.2, 0.3}), KinematicsStatus::kOk);
  const MonitorPair pair = m.closest(PairClass::kArmObstacle);
  ASSERT_TRUE(pair.found());
  ASSERT_EQ(pair.b.obstacle, h);
  Eigen::VectorXd d_dq(m.model().num_positions());
  Eigen::Vector3d d_dbase;
  ASSERT_TRUE(distance_gradient(m, pair, d_dq, &d_dbase));
  // Moving the obstacle by +s e_x is the same relative motion as moving the
  // base by −s e_x: the distance changes at the rate −d(d)/dx.
  auto distance_with_sphere_at = [&](const Eigen::Vector3d& c) {
    m.move_obstacle(h, Sphere(c, 0.05));
    return m.closest(PairClass::kArmObstacle).distance();
  };
  const Eigen::Vector3d c(1.2, 0.3, 0.9);
  const double fd_x = (distance_with_sphere_at(c + kStep * Eigen::Vector3d::UnitX()) -
                       distance_with_sphere_at(c - kStep * Eigen::Vector3d::UnitX())) /
                      (2.0 * kStep);
  m.move_obstacle(h, Sphere(c, 0.05));
  EXPECT_NEAR(-d_dbase.x(), fd_x, 1e-8);
  // The sphere's own rate along x is n_x (sphere–anything: the normal is the
  // direction from a's witness to the centre).
  EXPECT_NEAR(fd_x, pair.result.n_AB_W.x(), 1e-8);
  EXPECT_NEAR(d_dbase.y(), -pair.result.n_AB_W.y(), 1e-15);
  const Eigen::Vector3d p_0A = pair.result.p_WA - Eigen::Vector3d(0.1, 0.2, 0.0);
  EXPECT_NEAR(d_dbase.z(), -pair.result.n_AB_W.dot(Eigen::Vector3d::UnitZ().cross(p_0A)), 1e-15);
}

TEST(DistanceGradient, UndefinedCasesReturnFalseAndWriteNothing) {
  Scene scene = make_scene(2, 5);
  Monitor& m = scene.monitor;
  const int n = m.model().num_positions();
  Eigen::VectorXd d_dq = Eigen::VectorXd::Constant(n, 7.0);
  Eigen::Vector3d d_dbase = Eigen::Vector3d::Constant(7.0);
  auto untouched = [&] { return (d_dq.array() == 7.0).all() && (d_dbase.array() == 7.0).all(); };

  EXPECT_FALSE(distance_gradient(m, MonitorPair{}, d_dq, &d_dbase));  // no pair
  EXPECT_TRUE(untouched());
  const MonitorPair pair = m.closest();
  ASSERT_TRUE(pair.found());
  Eigen::VectorXd short_q(n - 1);
  EXPECT_FALSE(distance_gradient(m, pair, short_q, &d_dbase));  // d_dq of the wrong size
  MonitorPair bad_link = pair;
  bad_link.a.link = m.model().num_links();
  EXPECT_FALSE(distance_gradient(m, bad_link, d_dq, &d_dbase));
  MonitorPair nan_normal = pair;
  nan_normal.result.n_AB_W.x() = std::nan("");
  EXPECT_FALSE(distance_gradient(m, nan_normal, d_dq, &d_dbase));
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_wrong(6, n + 1);
  EXPECT_FALSE(distance_gradient(m, J_wrong, pair, d_dq, &d_dbase));
  EXPECT_TRUE(untouched());

  // With the caller's scratch: the same answer as with the stack's.
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::VectorXd with_scratch(n);
  ASSERT_TRUE(distance_gradient(m, J, pair, with_scratch, nullptr));
  ASSERT_TRUE(distance_gradient(m, pair, d_dq, nullptr));
  EXPECT_EQ(with_scratch, d_dq);
  EXPECT_TRUE((d_dbase.array() == 7.0).all());  // null d_dbase: nothing written
}

TEST(DistanceGradient, AllocatesNothing) {
  Scene scene = make_scene(7, 100);
  Monitor& m = scene.monitor;
  std::mt19937_64 rng(8);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 20; ++i) configurations.push_back(testing::random_q(m.model(), rng));
  Eigen::VectorXd d_dq(m.model().num_positions());
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.model().num_positions());
  Eigen::Vector3d d_dbase;
  int computed = 0;
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (const Eigen::VectorXd& q : configurations) {
    m.update(q, BasePose{0.1, 0.0, 0.2});
    for (const MonitorPair& p : m.closest_by_class()) {
      computed += distance_gradient(m, p, d_dq, &d_dbase);
      computed += distance_gradient(m, J, p, d_dq, &d_dbase);
    }
  }
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_EQ(computed, 2 * 5 * 20);
}

}  // namespace
}  // namespace clearance
