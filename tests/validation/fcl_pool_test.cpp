// The FCL child-process pool: answers of separated closed-form pairs match
// hand values, crashes and stalls (real ones and forced ones) are counted
// without taking the test down, and no worker is left behind.

#include "clearance/validation/fcl_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace clearance::validation {
namespace {

using Eigen::Vector3d;
using Pairs = std::vector<std::pair<Shape, Shape>>;

// Signed libccd on separated random pairs is GJK stopped at
// distance_tolerance 1e-9: measured distance errors up to 4e-8 m and
// witness errors up to 1e-4 m. The normal comes from the witnesses, so its
// error grows like 2 · witness error / gap.
constexpr double kDistanceTol = 2e-7;
constexpr double kWitnessTol = 1e-3;
// Per-pair CPU-time limit: generous for the CI's ASan build (a separated
// pair takes microseconds), short because every stall costs this long.
constexpr double kTestTimeout = 0.1;

struct Expected {
  double distance;
  Vector3d p_WA;
  Vector3d p_WB;
  Vector3d n_AB_W;
};

Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized();
}

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// A labelled set of pairs with hand answers where they are known.
struct Case {
  Pairs pairs;
  std::vector<std::optional<Expected>> expected;  // separated closed forms
  std::vector<std::string> kind;

  void add(const Shape& a, const Shape& b, std::optional<Expected> e, const std::string& k) {
    pairs.emplace_back(a, b);
    expected.push_back(std::move(e));
    kind.push_back(k);
  }
};

// Separated sphere–sphere: centres |rA + rB + gap| apart along u.
void add_separated_spheres(Case& c, std::mt19937& rng, int n) {
  for (int i = 0; i < n; ++i) {
    const Vector3d p(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Vector3d u = random_unit(rng);
    const double ra = uniform(rng, 0.05, 0.5);
    const double rb = uniform(rng, 0.05, 0.5);
    const double gap = uniform(rng, 0.01, 1.0);
    c.add(Sphere(p, ra), Sphere(p + (ra + rb + gap) * u, rb), Expected{gap, p + ra * u, p + (ra + gap) * u, u},
          "separated sphere-sphere");
  }
}

// Separated skew capsules: A along v through o, B along v × w through
// o + h w (w ⊥ v): the closest points are o and o + h w, gap h − rA − rB.
void add_crossing_capsules(Case& c, std::mt19937& rng, int n) {
  for (int i = 0; i < n; ++i) {
    const Vector3d o(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Vector3d v = random_unit(rng);
    const Vector3d w = v.cross(random_unit(rng)).normalized();
    const Vector3d t = v.cross(w);
    const double ra = uniform(rng, 0.05, 0.3);
    const double rb = uniform(rng, 0.05, 0.3);
    const double gap = uniform(rng, 0.01, 1.0);
    const double h = ra + rb + gap;
    const double la = uniform(rng, 0.2, 1.0);
    const double lb = uniform(rng, 0.2, 1.0);
    const Vector3d q = o + h * w;
    c.add(Capsule(o - la * v, o + 1.3 * la * v, ra), Capsule(q - 0.7 * lb * t, q + lb * t, rb),
          Expected{gap, o + ra * w, q - rb * w, w}, "crossing capsule-capsule");
  }
}

// Sphere in front of a random face of a rotated box, its centre projecting
// inside the face: the gap is along the face normal.
void add_sphere_box_faces(Case& c, std::mt19937& rng, int n) {
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = Eigen::AngleAxisd(uniform(rng, 0, 6.28), random_unit(rng)).toRotationMatrix();
    X_WB.translation() = Vector3d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Vector3d h(uniform(rng, 0.1, 0.6), uniform(rng, 0.1, 0.6), uniform(rng, 0.1, 0.6));
    const int axis = i % 3;
    const double side = (i / 3) % 2 == 0 ? 1.0 : -1.0;
    const double r = uniform(rng, 0.05, 0.4);
    const double gap = uniform(rng, 0.01, 1.0);
    Vector3d p_B;
    for (int k = 0; k < 3; ++k) p_B[k] = uniform(rng, -0.9, 0.9) * h[k];
    p_B[axis] = side * h[axis];
    Vector3d n_B = Vector3d::Zero();
    n_B[axis] = side;
    const Vector3d face_W = X_WB * p_B;
    const Vector3d n_W = X_WB.linear() * n_B;
    // A = sphere, B = box: the normal from A to B is −n_W.
    c.add(Sphere(face_W + (gap + r) * n_W, r), Box(X_WB, h), Expected{gap, face_W + gap * n_W, face_W, -n_W},
          "sphere-box face");
  }
}

Pairs penetrating_spheres(std::mt19937& rng, int n) {
  Pairs pairs;
  for (int i = 0; i < n; ++i) {
    const Vector3d p(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const double ra = uniform(rng, 0.05, 0.5);
    const double rb = uniform(rng, 0.05, 0.5);
    const double d = uniform(rng, 0.0, ra + rb);
    pairs.emplace_back(Sphere(p, ra), Sphere(p + d * random_unit(rng), rb));
  }
  return pairs;
}

// Capsules through points pa and pb with rA + rB > |pa − pb| >= the segment
// distance: penetrating by construction.
Pairs penetrating_capsules(std::mt19937& rng, int n) {
  Pairs pairs;
  for (int i = 0; i < n; ++i) {
    const Vector3d pa(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Vector3d pb = pa + uniform(rng, 0.0, 0.3) * random_unit(rng);
    const double sep = (pb - pa).norm();
    const double ra = uniform(rng, 0.05, 0.3);
    const double rb = std::max(0.05, sep - ra) + uniform(rng, 0.001, 0.3);
    const Vector3d va = random_unit(rng);
    const Vector3d vb = random_unit(rng);
    pairs.emplace_back(Capsule(pa - uniform(rng, 0, 0.5) * va, pa + uniform(rng, 0, 0.5) * va, ra),
                       Capsule(pb - uniform(rng, 0, 0.5) * vb, pb + uniform(rng, 0, 0.5) * vb, rb));
  }
  return pairs;
}

void expect_no_children() {
  int status = 0;
  errno = 0;
  EXPECT_EQ(::waitpid(-1, &status, WNOHANG), -1) << "a worker was left unreaped";
  EXPECT_EQ(errno, ECHILD);
}

void expect_sigpipe_restored() {
  struct sigaction current {};
  ::sigaction(SIGPIPE, nullptr, &current);
  EXPECT_EQ(current.sa_handler, SIG_DFL);
}

TEST(FclPool, MixedPairsWithCrashesAndStalls) {
  std::mt19937 rng(20240611);
  Case c;
  add_separated_spheres(c, rng, 100);
  add_crossing_capsules(c, rng, 40);
  add_sphere_box_faces(c, rng, 20);
  const std::size_t first_penetrating = c.pairs.size();
  for (auto& [a, b] : penetrating_spheres(rng, 20)) c.add(a, b, std::nullopt, "penetrating sphere-sphere");
  // Coincident centres: FCL's signed path never returns.
  const std::size_t first_coincident = c.pairs.size();
  for (int i = 0; i < 3; ++i) {
    const Vector3d p(0.1 * i, -0.2, 0.3);
    c.add(Sphere(p, 0.5), Sphere(p, 0.25 + 0.1 * i), std::nullopt, "coincident sphere-sphere");
  }
  // Half-spaces: distance skipped, collide by hand (floor z <= 0).
  const std::size_t first_halfspace = c.pairs.size();
  for (int i = 0; i < 10; ++i) {
    const double z = -0.5 + 0.1 * i + 0.05;  // -0.45 ... 0.45
    c.add(Halfspace(Vector3d::UnitZ(), 0.0), Sphere(Vector3d(i, -i, z), 0.2), std::nullopt, "halfspace-sphere");
  }
  const std::size_t n = c.pairs.size();

  FclPoolOptions options;
  options.solver = fcl_adapter::Solver::kLibccd;
  options.signed_distance = true;
  options.also_collide = true;
  options.timeout_s = kTestTimeout;
  options.workers = 2;
  options.chunk = 16;
  options.test_crash_index = 17;  // separated spheres: only the hook can fail them
  options.test_stall_index = 63;

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FclEvaluation> out = evaluate_with_fcl(c.pairs, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(out.size(), n);
  expect_no_children();
  expect_sigpipe_restored();

  EXPECT_EQ(out[17].outcome, FclOutcome::kCrash);
  EXPECT_EQ(out[63].outcome, FclOutcome::kStall);
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE("pair " + std::to_string(i) + " (" + c.kind[i] + ")");
    const FclEvaluation& e = out[i];
    if (i == 17 || i == 63) continue;
    if (c.expected[i]) {
      ASSERT_EQ(e.outcome, FclOutcome::kOk);
      const Expected& x = *c.expected[i];
      EXPECT_NEAR(e.result.distance, x.distance, kDistanceTol);
      EXPECT_LT((e.result.p_WA - x.p_WA).norm(), kWitnessTol);
      EXPECT_LT((e.result.p_WB - x.p_WB).norm(), kWitnessTol);
      EXPECT_LT((e.result.n_AB_W - x.n_AB_W).norm(), 2.0 * kWitnessTol / x.distance);
      EXPECT_TRUE(e.collide_evaluated);
      EXPECT_FALSE(e.collide);
    } else if (i >= first_halfspace) {
      EXPECT_EQ(e.outcome, FclOutcome::kSkipped);
      EXPECT_TRUE(std::isnan(e.result.distance));
      ASSERT_TRUE(e.collide_evaluated);
      const double z = std::get<Sphere>(c.pairs[i].second).p_WC.z();
      EXPECT_EQ(e.collide, z < 0.2);  // sphere of radius 0.2 reaches below z = 0
    } else if (i >= first_coincident) {
      EXPECT_EQ(e.outcome, FclOutcome::kStall);
    } else {
      ASSERT_GE(i, first_penetrating);
      EXPECT_NE(e.outcome, FclOutcome::kSkipped);
      if (e.outcome == FclOutcome::kOk) {
        EXPECT_TRUE(std::isfinite(e.result.distance));
      } else {
        EXPECT_TRUE(std::isnan(e.result.distance));
      }
    }
  }
  const FclOutcomeCounts counts = count_outcomes(out);
  EXPECT_EQ(counts.ok + counts.crash + counts.stall + counts.skipped, n);
  std::printf("[pool] %zu pairs: %zu ok, %zu crash, %zu stall, %zu skipped in %.2f s\n", n, counts.ok, counts.crash,
              counts.stall, counts.skipped, seconds);
}

TEST(FclPool, OneWorkerChunkOneMatchesHandValues) {
  std::mt19937 rng(7);
  Case c;
  add_separated_spheres(c, rng, 12);
  FclPoolOptions options;
  options.workers = 1;
  options.chunk = 1;
  options.timeout_s = kTestTimeout;
  options.test_crash_index = 0;   // the very first pair
  options.test_stall_index = 11;  // the very last pair
  const std::vector<FclEvaluation> out = evaluate_with_fcl(c.pairs, options);
  expect_no_children();
  EXPECT_EQ(out.front().outcome, FclOutcome::kCrash);
  EXPECT_EQ(out.back().outcome, FclOutcome::kStall);
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    ASSERT_EQ(out[i].outcome, FclOutcome::kOk) << i;
    EXPECT_NEAR(out[i].result.distance, c.expected[i]->distance, kDistanceTol) << i;
    EXPECT_FALSE(out[i].collide_evaluated);
  }
}

TEST(FclPool, WallClockBackstopKillsABlockedWorker) {
  std::mt19937 rng(3);
  Case c;
  add_separated_spheres(c, rng, 6);
  FclPoolOptions options;
  options.timeout_s = kTestTimeout;
  options.wall_timeout_s = 0.2;
  options.test_block_index = 2;  // sleeps: no CPU time, only the backstop fires
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FclEvaluation> out = evaluate_with_fcl(c.pairs, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_no_children();
  EXPECT_GE(seconds, 0.2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].outcome, i == 2 ? FclOutcome::kStall : FclOutcome::kOk) << i;
  }
}

TEST(FclPool, UnsignedIndepOnCrossingCapsulesIsExact) {
  std::mt19937 rng(11);
  Case c;
  add_crossing_capsules(c, rng, 30);
  FclPoolOptions options;
  options.solver = fcl_adapter::Solver::kIndep;
  options.signed_distance = false;
  options.timeout_s = kTestTimeout;
  const std::vector<FclEvaluation> out = evaluate_with_fcl(c.pairs, options);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].outcome, FclOutcome::kOk) << i;
    const Expected& x = *c.expected[i];
    EXPECT_NEAR(out[i].result.distance, x.distance, 1e-12) << i;  // closed form
    EXPECT_LT((out[i].result.p_WA - x.p_WA).norm(), 1e-12) << i;
    EXPECT_LT((out[i].result.n_AB_W - x.n_AB_W).norm(), 1e-12) << i;
  }
}

TEST(FclPool, IndepSignedIsSkippedButCollides) {
  const Pairs pairs = {{Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(1, 0, 0), 1.0)},
                       {Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(3, 0, 0), 1.0)}};
  FclPoolOptions options;
  options.solver = fcl_adapter::Solver::kIndep;
  options.signed_distance = true;
  options.also_collide = true;
  options.timeout_s = kTestTimeout;
  const std::vector<FclEvaluation> out = evaluate_with_fcl(pairs, options);
  ASSERT_EQ(out.size(), 2u);
  for (const FclEvaluation& e : out) {
    EXPECT_EQ(e.outcome, FclOutcome::kSkipped);
    EXPECT_TRUE(e.collide_evaluated);
  }
  EXPECT_TRUE(out[0].collide);
  EXPECT_FALSE(out[1].collide);
}

// Both Bullet engines through the pool: crossing capsules (closed form by
// hand), overlapping spheres (depth by hand, collide from the sign) and a
// half-space pair (skipped: Bullet has no convex half-space).
TEST(FclPool, BulletEnginesMatchHandValues) {
  std::mt19937 rng(5);
  Case c;
  add_crossing_capsules(c, rng, 8);
  c.add(Sphere(Vector3d::Zero(), 1.0), Sphere(Vector3d(0, 1.5, 0), 1.0), std::nullopt, "overlapping spheres");
  c.add(Sphere(Vector3d::Zero(), 1.0), Halfspace(Vector3d::UnitZ(), -3.0), std::nullopt, "half-space");
  for (const PoolEngine engine : {PoolEngine::kBullet, PoolEngine::kBulletGjk}) {
    SCOPED_TRACE(engine == PoolEngine::kBullet ? "btGjkEpaSolver2" : "btGjkPairDetector");
    FclPoolOptions options;
    options.engine = engine;
    options.timeout_s = kTestTimeout;
    const std::vector<FclEvaluation> out = evaluate_with_fcl(c.pairs, options);
    expect_no_children();
    ASSERT_EQ(out.size(), 10u);
    for (std::size_t i = 0; i < 8; ++i) {
      ASSERT_EQ(out[i].outcome, FclOutcome::kOk) << i;
      EXPECT_NEAR(out[i].result.distance, c.expected[i]->distance, 1e-9) << i;
      EXPECT_TRUE(out[i].collide_evaluated && !out[i].collide) << i;
    }
    ASSERT_EQ(out[8].outcome, FclOutcome::kOk);
    EXPECT_NEAR(out[8].result.distance, -0.5, 1e-9);
    EXPECT_TRUE(out[8].collide);
    EXPECT_EQ(out[9].outcome, FclOutcome::kSkipped);
  }
}

TEST(FclPool, BadArgumentsThrow) {
  const Pairs pairs = {{Sphere(), Sphere(Vector3d(1, 0, 0), 0.1)}};
  FclPoolOptions options;
  options.timeout_s = 0.0;
  EXPECT_THROW(evaluate_with_fcl(pairs, options), std::invalid_argument);
  options = FclPoolOptions{};
  options.workers = 0;
  EXPECT_THROW(evaluate_with_fcl(pairs, options), std::invalid_argument);
  options = FclPoolOptions{};
  options.chunk = 0;
  EXPECT_THROW(evaluate_with_fcl(pairs, options), std::invalid_argument);
  Sphere bad;
  bad.radius = -1.0;
  EXPECT_THROW(evaluate_with_fcl({{bad, Sphere()}}, FclPoolOptions{}), std::invalid_argument);
  EXPECT_TRUE(evaluate_with_fcl({}, FclPoolOptions{}).empty());
  expect_no_children();
}

// Measurement, not a check (run with --gtest_also_run_disabled_tests):
// FCL's signed libccd path on random penetrating pairs, default options.
TEST(FclPool, DISABLED_MeasurePenetratingPairs) {
  std::mt19937 rng(1);
  const std::pair<const char*, Pairs> sets[] = {{"sphere-sphere", penetrating_spheres(rng, 2000)},
                                                {"capsule-capsule", penetrating_capsules(rng, 2000)}};
  const auto children_cpu = [] {
    rusage u{};
    ::getrusage(RUSAGE_CHILDREN, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  for (const auto& [name, pairs] : sets) {
    const double cpu0 = children_cpu();
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<FclEvaluation> out = evaluate_with_fcl(pairs, FclPoolOptions{});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = children_cpu() - cpu0;
    const FclOutcomeCounts k = count_outcomes(out);
    std::size_t positive = 0;
    double worst_sphere_error = 0.0;  // against |c_B − c_A| − r_A − r_B
    for (std::size_t i = 0; i < out.size(); ++i) {
      const FclEvaluation& e = out[i];
      if (e.outcome != FclOutcome::kOk) continue;
      positive += !(e.result.distance < 0.0);
      if (const auto* a = std::get_if<Sphere>(&pairs[i].first)) {
        const auto& b = std::get<Sphere>(pairs[i].second);
        const double truth = (b.p_WC - a->p_WC).norm() - a->radius - b.radius;
        worst_sphere_error = std::max(worst_sphere_error, std::abs(e.result.distance - truth));
      }
    }
    if (worst_sphere_error > 0.0) std::printf("[measure] worst sphere-sphere error %.3g m\n", worst_sphere_error);
    std::printf(
        "[measure] %s: %zu pairs, %zu ok (%zu of them not negative), %zu crash, %zu stall in %.2f s wall, "
        "%.2f s worker CPU\n",
        name, pairs.size(), k.ok, positive, k.crash, k.stall, seconds, cpu);
  }
  expect_no_children();
}

}  // namespace
}  // namespace clearance::validation
