// FclMonitor against hand-derived answers, and the monitor against its FCL
// mirror on randomized scenes (our two robots among random spheres, capsules
// and boxes). Where FCL computes a closed form (sphere–sphere,
// sphere–capsule, capsule–capsule, sphere–box) both engines must agree to
// 1e-9 m on every separated pair, every minimum and every range query; on
// GJK pairs (capsule–box, box–box) our distance is checked against the exact
// reference instead, and FCL's error is measured and printed.
//
// CI's sanitizer pass scales the scene count down (CLEARANCE_TEST_SCALE).

#include "clearance/adapters/fcl_monitor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "clearance/validation/reference.h"

namespace clearance::fcl_adapter {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
// FCL's closed forms and ours are both exact up to the rounding of a few
// dozen operations on metre-sized inputs.
constexpr double kClosedFormTol = 1e-9;
// Our kernels against the exact reference (the validation suite's bound).
constexpr double kReferenceTol = 1e-9;
// Pairs this close to a threshold (0 for verdicts, d for ranges) have an
// ambiguous answer under rounding and are not compared.
constexpr double kAmbiguous = 1e-9;
// FCL GJK errors above this are counted in the summary.
constexpr double kGjkCountedError = 1e-6;
// "Every pair": no pair of our scenes is this far apart (m).
constexpr double kEveryPair = 1e3;
// Hand cases: decimal inputs, a handful of operations.
constexpr double kHandTol = 1e-12;

std::string robot_path(const char* file) { return std::string(CLEARANCE_PROJECT_DIR) + "/robots/" + file; }

double test_scale() {
  const char* scale = std::getenv("CLEARANCE_TEST_SCALE");
  return scale ? std::atof(scale) : 1.0;
}
int scaled(int n, int at_least) { return std::max(at_least, static_cast<int>(std::lround(n * test_scale()))); }

// --- Pair bookkeeping.

// A pair by its bodies, robot-internal pairs in a fixed order: (link,
// element, kind, link or obstacle id, element or -1).
using Key = std::array<int, 5>;
Key key_of(const MonitorPair& p) {
  if (p.b.kind == BodyKind::kObstacle) return {p.a.link, p.a.element, 2, p.b.obstacle.id, -1};
  std::array<int, 2> a{p.a.link, p.a.element};
  std::array<int, 2> b{p.b.link, p.b.element};
  if (b < a) std::swap(a, b);
  return {a[0], a[1], 1, b[0], b[1]};
}
std::string key_name(const Key& k) {
  std::ostringstream s;
  s << "link " << k[0] << "/" << k[1] << (k[2] == 1 ? " - link " : " - obstacle ") << k[3];
  if (k[2] == 1) s << "/" << k[4];
  return s.str();
}
using PairMap = std::map<Key, MonitorPair>;
PairMap by_key(const std::vector<MonitorPair>& pairs) {
  PairMap out;
  for (const MonitorPair& p : pairs) {
    const bool inserted = out.emplace(key_of(p), p).second;
    EXPECT_TRUE(inserted) << "pair listed twice: " << key_name(key_of(p));
  }
  return out;
}

const Shape& shape_of(const Monitor& monitor, const Body& body) {
  return body.kind == BodyKind::kLink ? monitor.element_shape(body.link, body.element)
                                      : monitor.obstacle(body.obstacle);
}

enum class Kind { kSphere, kCapsule, kBox, kHalfspace };
// As FCL sees it: make_geometry turns a zero-length capsule into a sphere.
Kind fcl_kind(const Shape& s) {
  if (std::holds_alternative<Sphere>(s)) return Kind::kSphere;
  if (const auto* c = std::get_if<Capsule>(&s)) return c->p_WP == c->p_WQ ? Kind::kSphere : Kind::kCapsule;
  if (std::holds_alternative<Box>(s)) return Kind::kBox;
  return Kind::kHalfspace;
}
// FCL 0.7's GST_INDEP closed forms; every other shape pair goes through GJK.
bool fcl_closed_form(const Shape& a, const Shape& b) {
  const Kind ka = fcl_kind(a);
  const Kind kb = fcl_kind(b);
  if (ka == Kind::kHalfspace || kb == Kind::kHalfspace) return false;
  if (ka == Kind::kSphere || kb == Kind::kSphere) return true;
  return ka == Kind::kCapsule && kb == Kind::kCapsule;
}

double reference_distance(const Shape& a, const Shape& b) {
  return static_cast<double>(validation::reference_signed_distance(a, b).distance);
}
double off_surface(const Shape& s, const Vector3d& p_W) {
  return std::abs(static_cast<double>(validation::reference_point_signed_distance(s, p_W.cast<long double>())));
}

// --- What a run measured.

struct Stats {
  int scenes = 0;
  long pairs_compared = 0;
  long closed_separated = 0;
  double closed_max_diff = 0.0;           // |ours − FCL| on separated closed-form pairs
  double closed_max_witness_error = 0.0;  // FCL's witnesses: off the surfaces, or |p_WB − p_WA| ≠ distance
  long closed_overlapping = 0;
  long gjk_pairs = 0;
  double ours_max_reference_error = 0.0;  // on GJK pairs
  long gjk_separated = 0;
  double gjk_fcl_max_error = 0.0;   // |FCL − reference| on separated GJK pairs
  long gjk_fcl_over = 0;            // ... over kGjkCountedError
  long gjk_fcl_verdict_misses = 0;  // FCL's verdict (d <= 0) disagrees with the reference
  long minima_compared = 0;
  long minima_same_pair = 0;
  double minima_same_gjk_pair_max_diff = 0.0;  // FCL's error when both pick the same GJK pair
  long minima_other_pair_gjk = 0;              // a GJK pair explains a different minimum
  double minima_other_pair_max_diff = 0.0;
  long minima_overlapping = 0;
  long range_pairs_compared = 0;
  long range_gjk_disagreements = 0;
  // FCL's GJK error by shape pair ("box-capsule", "box-box"): samples, max, count over kGjkCountedError.
  struct GjkError {
    long samples = 0;
    double max_error = 0.0;
    long over = 0;
    std::string worst;  // the worst pair's distances
  };
  std::map<std::string, GjkError> gjk_by_type;

  void print(const std::string& name) const {
    std::cout << "[" << name << "] scenes " << scenes << ", pairs compared " << pairs_compared
              << "\n  closed-form: separated " << closed_separated << ", max |ours - FCL| " << closed_max_diff
              << " m, FCL witness max error " << closed_max_witness_error << " m, overlapping (verdict checked) "
              << closed_overlapping << "\n  GJK pairs " << gjk_pairs << ": ours max |ours - reference| "
              << ours_max_reference_error << " m; FCL on " << gjk_separated << " separated: max |FCL - reference| "
              << gjk_fcl_max_error << " m, " << gjk_fcl_over << " over " << kGjkCountedError << " m, "
              << gjk_fcl_verdict_misses << " verdict disagreements\n  minima compared " << minima_compared
              << " (same pair " << minima_same_pair << ", max |ours - FCL| on those that are GJK pairs "
              << minima_same_gjk_pair_max_diff << " m; other pair through a GJK pair " << minima_other_pair_gjk
              << ", max |ours - FCL| then " << minima_other_pair_max_diff << " m; overlapping " << minima_overlapping
              << ")\n  range memberships compared " << range_pairs_compared << ", GJK disagreements "
              << range_gjk_disagreements << "\n";
    for (const auto& [type, e] : gjk_by_type) {
      std::cout << "  FCL GJK " << type << ": " << e.samples << " separated, max error " << e.max_error << " m, "
                << e.over << " over " << kGjkCountedError << " m" << (e.worst.empty() ? "" : "; worst: ") << e.worst
                << "\n";
    }
    ::testing::Test::RecordProperty("scenes", scenes);
    ::testing::Test::RecordProperty("closed_form_max_diff_m", std::to_string(closed_max_diff));
    ::testing::Test::RecordProperty("gjk_fcl_max_error_m", std::to_string(gjk_fcl_max_error));
    ::testing::Test::RecordProperty("gjk_fcl_over_1e-6", std::to_string(gjk_fcl_over));
  }
};

// --- The comparison of one scene.

class SceneComparison {
 public:
  SceneComparison(const Monitor& monitor, const FclMonitor& fcl, Stats& stats)
      : monitor_(monitor), fcl_(fcl), stats_(stats) {}

  void run() {
    compare_every_pair();
    compare_minima();
    for (double d : {0.0, 0.05, 0.2}) compare_range(d);
    compare_per_link();
  }

 private:
  bool closed_form(const MonitorPair& p) const {
    return fcl_closed_form(shape_of(monitor_, p.a), shape_of(monitor_, p.b));
  }

  // Every pair through pairs_within(kEveryPair): one distance per pair per engine.
  void compare_every_pair() {
    std::vector<MonitorPair> ours;
    std::vector<MonitorPair> theirs;
    monitor_.pairs_within(kEveryPair, ours);
    fcl_.pairs_within(kEveryPair, theirs);
    int elements = 0;
    for (const Link& link : monitor_.model().links()) elements += static_cast<int>(link.collisions.size());
    const std::size_t expected =
        static_cast<std::size_t>(monitor_.num_robot_pairs() + elements * monitor_.num_obstacles());
    ASSERT_EQ(ours.size(), expected);
    ASSERT_EQ(theirs.size(), expected);
    EXPECT_EQ(fcl_.num_robot_pairs(), monitor_.num_robot_pairs());
    ours_ = by_key(ours);
    theirs_ = by_key(theirs);
    for (const auto& [key, o] : ours_) {
      SCOPED_TRACE(key_name(key));
      const auto it = theirs_.find(key);
      ASSERT_NE(it, theirs_.end());
      const MonitorPair& f = it->second;
      EXPECT_EQ(f.pair_class, o.pair_class);
      EXPECT_EQ(f.a.link, o.a.link);  // the same body a
      EXPECT_EQ(f.a.element, o.a.element);
      compare_pair(o, f);
    }
  }

  void compare_pair(const MonitorPair& o, const MonitorPair& f) {
    ++stats_.pairs_compared;
    const Shape& a = shape_of(monitor_, o.a);
    const Shape& b = shape_of(monitor_, o.b);
    const double ours = o.distance();
    const double theirs = f.distance();
    if (fcl_closed_form(a, b)) {
      if (ours > kAmbiguous) {
        ++stats_.closed_separated;
        EXPECT_NEAR(theirs, ours, kClosedFormTol);
        stats_.closed_max_diff = std::max(stats_.closed_max_diff, std::abs(theirs - ours));
        const SignedDistanceResult& r = f.result;
        const double witness_error =
            std::max({off_surface(a, r.p_WA), off_surface(b, r.p_WB), std::abs((r.p_WB - r.p_WA).norm() - theirs),
                      (r.p_WB - r.p_WA - theirs * r.n_AB_W).norm()});
        EXPECT_LE(witness_error, kClosedFormTol) << r.p_WA.transpose() << " / " << r.p_WB.transpose();
        stats_.closed_max_witness_error = std::max(stats_.closed_max_witness_error, witness_error);
      } else if (ours < -kAmbiguous) {
        ++stats_.closed_overlapping;
        EXPECT_LE(theirs, 0.0) << "ours " << ours;
        EXPECT_TRUE(f.result.n_AB_W.array().isNaN().all());  // FCL gives no normal there
      }
      return;
    }
    ++stats_.gjk_pairs;
    const double reference = reference_distance(a, b);
    EXPECT_NEAR(ours, reference, kReferenceTol);
    stats_.ours_max_reference_error = std::max(stats_.ours_max_reference_error, std::abs(ours - reference));
    if (std::abs(reference) <= kAmbiguous) return;
    if ((theirs <= 0.0) != (reference < 0.0)) ++stats_.gjk_fcl_verdict_misses;
    if (reference > 0.0 && theirs > 0.0) {
      ++stats_.gjk_separated;
      const double error = std::abs(theirs - reference);
      stats_.gjk_fcl_max_error = std::max(stats_.gjk_fcl_max_error, error);
      if (error > kGjkCountedError) ++stats_.gjk_fcl_over;
      std::string type = std::string(shape_name(a)) + "-" + shape_name(b);
      if (type == "capsule-box") type = "box-capsule";
      Stats::GjkError& e = stats_.gjk_by_type[type];
      ++e.samples;
      if (error > kGjkCountedError) ++e.over;
      if (error > e.max_error) {
        e.max_error = error;
        std::ostringstream worst;
        worst.precision(12);
        worst << "reference " << reference << " m, FCL " << theirs << " m";
        e.worst = worst.str();
      }
    }
  }

  // Each engine's minimum is the least of its own pair values (the broad
  // phase loses nothing); the two minima agree where FCL is exact.
  void compare_minimum(const MonitorPair& o, const MonitorPair& f, const std::string& what) {
    SCOPED_TRACE(what);
    ASSERT_EQ(o.found(), f.found());
    if (!o.found()) return;
    const Key ko = key_of(o);
    const Key kf = key_of(f);
    ASSERT_TRUE(ours_.count(ko) && theirs_.count(kf));
    EXPECT_EQ(o.distance(), ours_.at(ko).distance());
    EXPECT_EQ(f.distance(), theirs_.at(kf).distance());
    ++stats_.minima_compared;
    if (o.distance() < -kAmbiguous) {
      ++stats_.minima_overlapping;
      // Our overlapping pair is overlapping in FCL too, so FCL's minimum is <= 0.
      if (closed_form(o)) {
        EXPECT_LE(f.distance(), 0.0) << "ours " << o.distance() << " at " << key_name(ko);
      }
      return;
    }
    if (o.distance() <= kAmbiguous) return;
    if (ko == kf) {
      ++stats_.minima_same_pair;
      EXPECT_EQ(f.pair_class, o.pair_class);
      if (closed_form(o)) {
        EXPECT_NEAR(f.distance(), o.distance(), kClosedFormTol);
      } else {
        stats_.minima_same_gjk_pair_max_diff =
            std::max(stats_.minima_same_gjk_pair_max_diff, std::abs(f.distance() - o.distance()));
      }
      return;
    }
    const double diff = std::abs(f.distance() - o.distance());
    if (closed_form(o) && closed_form(f)) {
      // Two exact engines may differ only on a tie.
      EXPECT_LE(diff, kClosedFormTol) << "ours " << key_name(ko) << " at " << o.distance() << ", FCL " << key_name(kf)
                                      << " at " << f.distance();
      return;
    }
    // A GJK pair is involved: FCL over-estimated ours (o GJK) or
    // under-estimated its own (f GJK). Ours stays the true minimum.
    ++stats_.minima_other_pair_gjk;
    stats_.minima_other_pair_max_diff = std::max(stats_.minima_other_pair_max_diff, diff);
    if (closed_form(f)) {
      EXPECT_GE(f.distance(), o.distance() - kClosedFormTol);
    }
    if (!closed_form(o)) {
      EXPECT_NEAR(o.distance(), reference_distance(shape_of(monitor_, o.a), shape_of(monitor_, o.b)), kReferenceTol);
    }
    EXPECT_GE(ours_.at(kf).distance(), o.distance());
  }

  void compare_minima() {
    const ClassMinimums ours = monitor_.closest_by_class();
    const ClassMinimums theirs = fcl_.closest_by_class();
    double least_fcl = std::numeric_limits<double>::infinity();
    for (int c = 0; c < kNumPairClasses; ++c) {
      const auto pair_class = static_cast<PairClass>(c);
      const MonitorPair& f = theirs[static_cast<std::size_t>(c)];
      compare_minimum(ours[static_cast<std::size_t>(c)], f, std::string("class ") + pair_class_name(pair_class));
      EXPECT_EQ(f.distance(), fcl_.closest(pair_class).distance());
      // Independent of the broad phase: the least value of the class, each engine's own.
      double least = std::numeric_limits<double>::infinity();
      for (const auto& [key, p] : theirs_) {
        if (p.pair_class == pair_class) least = std::min(least, p.distance());
      }
      EXPECT_EQ(f.distance(), least) << "FCL, " << pair_class_name(pair_class);
      least_fcl = std::min(least_fcl, least);
      double least_ours = std::numeric_limits<double>::infinity();
      for (const auto& [key, p] : ours_) {
        if (p.pair_class == pair_class) least_ours = std::min(least_ours, p.distance());
      }
      EXPECT_EQ(ours[static_cast<std::size_t>(c)].distance(), least_ours) << "ours, " << pair_class_name(pair_class);
    }
    const MonitorPair f = fcl_.closest();
    EXPECT_EQ(f.distance(), least_fcl);
    compare_minimum(monitor_.closest(), f, "closest overall");
  }

  void compare_range(double d) {
    SCOPED_TRACE("pairs_within " + std::to_string(d));
    std::vector<MonitorPair> ours;
    std::vector<MonitorPair> theirs;
    monitor_.pairs_within(d, ours);
    fcl_.pairs_within(d, theirs);
    const PairMap in_ours = by_key(ours);
    const PairMap in_theirs = by_key(theirs);
    for (const auto& [key, o] : ours_) {
      const MonitorPair& f = theirs_.at(key);
      // Each engine's set is exactly its pairs at <= d.
      EXPECT_EQ(in_ours.count(key) == 1, o.distance() <= d) << key_name(key);
      EXPECT_EQ(in_theirs.count(key) == 1, f.distance() <= d) << key_name(key);
      if (std::abs(o.distance() - d) <= kAmbiguous) continue;
      ++stats_.range_pairs_compared;
      const bool agree = in_ours.count(key) == in_theirs.count(key);
      if (closed_form(o)) {
        EXPECT_TRUE(agree) << key_name(key) << ": ours " << o.distance() << ", FCL " << f.distance();
      } else if (!agree) {
        ++stats_.range_gjk_disagreements;  // ours is checked against the reference in compare_pair
      }
    }
  }

  void compare_per_link() {
    std::vector<MonitorPair> ours;
    std::vector<MonitorPair> theirs;
    monitor_.closest_per_link(ours);
    fcl_.closest_per_link(theirs);
    ASSERT_EQ(ours.size(), static_cast<std::size_t>(monitor_.model().num_links()));
    ASSERT_EQ(theirs.size(), ours.size());
    for (std::size_t l = 0; l < ours.size(); ++l) {
      if (theirs[l].found()) {
        EXPECT_EQ(theirs[l].a.link, static_cast<int>(l));
      }
      compare_minimum(ours[l], theirs[l], "closest_per_link " + monitor_.model().links()[l].name);
    }
  }

  const Monitor& monitor_;
  const FclMonitor& fcl_;
  Stats& stats_;
  PairMap ours_;    // every pair, ours
  PairMap theirs_;  // every pair, FCL
};

// --- Random scenes.

Eigen::VectorXd random_q(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_positions());
  for (int i = 0; i < q.size(); ++i) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits;
    const double lo = std::isfinite(lim.lower) ? lim.lower : -kPi;
    const double hi = std::isfinite(lim.upper) ? lim.upper : kPi;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Spheres, capsules and boxes 2–40 cm across, centred in the 2 m cube above
// the base footprint; mostly spheres and capsules so that most pairs with our
// capsule arms are FCL closed forms.
Shape random_obstacle(std::mt19937_64& rng, const Vector3d& p_W0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const Vector3d p_WC = p_W0 + Vector3d(in(-1.0, 1.0), in(-1.0, 1.0), in(0.0, 2.0));
  const double pick = u(rng);
  if (pick < 0.45) return Sphere(p_WC, in(0.01, 0.2));
  if (pick < 0.8) {
    const Vector3d half = 0.5 * in(0.02, 0.2) * random_rotation(rng).col(0);
    return Capsule(p_WC - half, p_WC + half, in(0.01, 0.1));
  }
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = random_rotation(rng);
  X_WB.translation() = p_WC;
  return Box(X_WB, Vector3d(in(0.01, 0.2), in(0.01, 0.2), in(0.01, 0.2)));
}

// Scenes on one robot: one Monitor and one mirror reused, obstacles rebuilt,
// partly removed and moved each time (so handles are not dense); each
// obstacle set is compared at two robot configurations.
Stats run_random_scenes(const char* urdf, int scenes, int max_obstacles, std::uint64_t seed) {
  Monitor monitor(load_urdf(robot_path(urdf)));
  FclMonitor fcl(monitor);
  Stats stats;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < scenes; ++s) {
    SCOPED_TRACE(std::string(urdf) + " scene " + std::to_string(s));
    const BasePose base{-1.0 + 2.0 * u(rng), -1.0 + 2.0 * u(rng), -kPi + 2.0 * kPi * u(rng)};
    const Vector3d p_W0(base.x, base.y, 0.0);
    // Log-uniform in [1, max]: as many nearly empty scenes as crowded ones.
    const int count = static_cast<int>(std::lround(std::exp(u(rng) * std::log(static_cast<double>(max_obstacles)))));
    monitor.clear_obstacles();
    std::vector<ObstacleHandle> handles;
    for (int i = 0; i < count + count / 10; ++i) handles.push_back(monitor.add_obstacle(random_obstacle(rng, p_W0)));
    std::shuffle(handles.begin(), handles.end(), rng);
    for (int i = 0; i < count / 10; ++i) monitor.remove_obstacle(handles[static_cast<std::size_t>(i)]);
    for (int i = count / 10; i < count / 10 + count / 10; ++i) {
      monitor.move_obstacle(handles[static_cast<std::size_t>(i)], random_obstacle(rng, p_W0));
    }
    monitor.update_checked(random_q(monitor.model(), rng), base);
    fcl.sync_obstacles(monitor);
    fcl.sync(monitor);
    EXPECT_EQ(fcl.num_mirrored_obstacles(), monitor.num_obstacles());
    SceneComparison(monitor, fcl, stats).run();
    ++stats.scenes;
    // The control-loop path: the robot moves, the obstacles stay, sync() alone.
    monitor.update_checked(random_q(monitor.model(), rng), base);
    fcl.sync(monitor);
    SceneComparison(monitor, fcl, stats).run();
    ++stats.scenes;
    if (::testing::Test::HasFatalFailure()) break;
  }
  return stats;
}

TEST(FclMonitor, MatchesTheMonitorOnTheMobileManipulator) {
  const Stats stats = run_random_scenes("dual_arm_box.urdf", scaled(1500, 4), 200, 2026);
  stats.print("dual_arm_box");
  // Both kinds of pair well represented at any scale.
  EXPECT_GT(stats.closed_separated, 20 * stats.scenes);
  EXPECT_GT(stats.gjk_separated, 5 * stats.scenes);
  EXPECT_GT(stats.closed_overlapping, 0);
}

TEST(FclMonitor, MatchesTheMonitorOnGen3) {
  const Stats stats = run_random_scenes("gen3.urdf", scaled(800, 4), 120, 7);
  stats.print("gen3");
  EXPECT_GT(stats.closed_separated, 20 * stats.scenes);
  EXPECT_GT(stats.gjk_separated, 0);
}

// --- Hand-derived cases.

// Gen3 at q = 0 on a base at (0.5, -0.3), yaw 0. base_link's collision
// cylinder (origin (-0.004301668, 0, 0.081910041), radius 0.050752, length
// 0.163823) is the capsule of that radius on the vertical segment x =
// 0.5 - 0.004301668, y = -0.3, z in [-1.459e-6, 0.163821541]. A sphere of
// radius 0.1 at (1.0, -0.3, 0.08) faces the segment's interior, so the
// distance is (1.0 - 0.495698332) - 0.050752 - 0.1 = 0.353549668, with the
// witnesses at x = 0.495698332 + 0.050752 and x = 0.9 on the line y = -0.3,
// z = 0.08.
TEST(FclMonitor, HandSphereBesideGen3Base) {
  Monitor monitor(load_urdf(robot_path("gen3.urdf")));
  monitor.update_checked(Eigen::VectorXd::Zero(monitor.model().num_positions()), BasePose{0.5, -0.3, 0.0});
  const ObstacleHandle sphere = monitor.add_obstacle(Sphere(Vector3d(1.0, -0.3, 0.08), 0.1));
  FclMonitor fcl(monitor);
  const int base_link = monitor.model().link_index("base_link");
  for (const MonitorPair& p : {monitor.closest(PairClass::kBaseObstacle), fcl.closest(PairClass::kBaseObstacle)}) {
    ASSERT_TRUE(p.found());
    EXPECT_EQ(p.a.link, base_link);
    EXPECT_EQ(p.b.obstacle, sphere);
    EXPECT_NEAR(p.distance(), 0.353549668, kHandTol);
    EXPECT_LT((p.result.p_WA - Vector3d(0.546450332, -0.3, 0.08)).norm(), kHandTol) << p.result.p_WA.transpose();
    EXPECT_LT((p.result.p_WB - Vector3d(0.9, -0.3, 0.08)).norm(), kHandTol) << p.result.p_WB.transpose();
    EXPECT_LT((p.result.n_AB_W - Vector3d::UnitX()).norm(), kHandTol);
  }
}

// The mobile manipulator's base box (0.66 x 0.60 x 0.30, centred 0.15 above
// the base frame) on a base at (0.5, -0.3), yaw pi/2: its face x_0 = 0.33
// faces world +y at y = -0.3 + 0.33 = 0.03. A sphere of radius 0.1 at base
// (1.0, 0, 0.15) = world (0.5, 0.7, 0.15) is 1.0 - 0.33 - 0.1 = 0.57 away
// (closed form); an axis-aligned cube of half side 0.1 at base (-1.0, 0,
// 0.15) = world (0.5, -1.3, 0.15) is 0.57 away too (GJK in FCL, so within
// 1e-6 there; the witnesses lie on the two facing faces, world y = -0.63 and
// y = -1.2, the world frame check of FCL's GJK witnesses).
TEST(FclMonitor, HandObstaclesBesideTheMobileBase) {
  Monitor monitor(load_urdf(robot_path("dual_arm_box.urdf")));
  monitor.update_checked(Eigen::VectorXd::Zero(monitor.model().num_positions()), BasePose{0.5, -0.3, kPi / 2});
  const int base_link = monitor.model().link_index("base_link");
  {
    const ObstacleHandle sphere = monitor.add_obstacle(Sphere(Vector3d(0.5, 0.7, 0.15), 0.1));
    FclMonitor fcl(monitor);
    for (const MonitorPair& p : {monitor.closest(PairClass::kBaseObstacle), fcl.closest(PairClass::kBaseObstacle)}) {
      ASSERT_TRUE(p.found());
      EXPECT_EQ(p.a.link, base_link);
      EXPECT_EQ(p.b.obstacle, sphere);
      EXPECT_NEAR(p.distance(), 0.57, kHandTol);
      EXPECT_LT((p.result.p_WA - Vector3d(0.5, 0.03, 0.15)).norm(), kHandTol) << p.result.p_WA.transpose();
      EXPECT_LT((p.result.p_WB - Vector3d(0.5, 0.6, 0.15)).norm(), kHandTol) << p.result.p_WB.transpose();
    }
    monitor.remove_obstacle(sphere);
  }
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Vector3d(0.5, -1.3, 0.15);
  const ObstacleHandle cube = monitor.add_obstacle(Box(X_WC, Vector3d::Constant(0.1)));
  FclMonitor fcl(monitor);
  const MonitorPair ours = monitor.closest(PairClass::kBaseObstacle);
  const MonitorPair theirs = fcl.closest(PairClass::kBaseObstacle);
  for (const MonitorPair* p : {&ours, &theirs}) {
    ASSERT_TRUE(p->found());
    EXPECT_EQ(p->a.link, base_link);
    EXPECT_EQ(p->b.obstacle, cube);
  }
  EXPECT_NEAR(ours.distance(), 0.57, kHandTol);
  EXPECT_NEAR(theirs.distance(), 0.57, kGjkCountedError);
  EXPECT_NEAR(theirs.result.p_WA.y(), -0.63, kGjkCountedError);
  EXPECT_NEAR(theirs.result.p_WB.y(), -1.2, kGjkCountedError);
  // On the facing faces' common patch: |x - 0.5| <= 0.1, z in [0.05, 0.25].
  EXPECT_LE(std::abs(theirs.result.p_WA.x() - 0.5), 0.1 + kGjkCountedError);
  EXPECT_LE(std::abs(theirs.result.p_WA.z() - 0.15), 0.1 + kGjkCountedError);
  std::cout << "FCL GJK box-box hand case: distance error " << theirs.distance() - 0.57 << " m\n";
}

// Half-spaces are not mirrored into the manager; fcl::collide sees them.
TEST(FclMonitor, HalfspacesAreSkippedByDistanceAndSeenByCollide) {
  Monitor monitor(load_urdf(robot_path("dual_arm_box.urdf")));
  const ObstacleHandle floor = monitor.add_obstacle(Halfspace(Vector3d::UnitZ(), -0.01));
  monitor.add_obstacle(Sphere(Vector3d(2.0, 0.0, 0.15), 0.1));
  FclMonitor fcl(monitor);
  EXPECT_EQ(fcl.num_mirrored_obstacles(), 1);
  EXPECT_EQ(fcl.num_skipped_halfspaces(), 1);
  EXPECT_FALSE(fcl.collides_with_halfspaces());
  // The sphere: 2.0 - 0.33 - 0.1 from the base box (our closest is the floor, 0.01 away).
  EXPECT_NEAR(fcl.closest(PairClass::kBaseObstacle).distance(), 1.57, kHandTol);
  EXPECT_NEAR(monitor.closest(PairClass::kBaseObstacle).distance(), 0.01, kHandTol);
  std::vector<MonitorPair> within;
  fcl.pairs_within(kEveryPair, within);
  for (const MonitorPair& p : within) EXPECT_NE(p.b.obstacle, floor);

  monitor.move_obstacle(floor, Halfspace(Vector3d::UnitZ(), 0.05));  // cuts the base box
  fcl.sync_obstacles(monitor);
  EXPECT_TRUE(fcl.collides_with_halfspaces());
}

// An empty scene: no obstacle pairs; robot pairs still answered.
TEST(FclMonitor, NoObstacles) {
  Monitor monitor(load_urdf(robot_path("gen3.urdf")));
  FclMonitor fcl(monitor);
  EXPECT_FALSE(fcl.closest(PairClass::kArmObstacle).found());
  EXPECT_FALSE(fcl.closest(PairClass::kBaseObstacle).found());
  EXPECT_EQ(fcl.closest(PairClass::kSelf).found(), monitor.closest(PairClass::kSelf).found());
  EXPECT_EQ(fcl.num_robot_pairs(), monitor.num_robot_pairs());
}

}  // namespace
}  // namespace clearance::fcl_adapter
