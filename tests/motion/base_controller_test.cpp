// The unicycle integrator against the closed-form arc, and the base
// controller in closed loop on that exact unicycle: goals reached within the
// tolerances with every limit kept, obstacles avoided with the clearance
// computed here by circle geometry, and the degenerate inputs.

#include "clearance/motion/base_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "clearance/motion/angles.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.01;
constexpr int kMaxSteps = 6000;  // 60 s at kDt
// Slack for comparing a command with its limits: a few ulps of the values.
constexpr double kLimitSlack = 1e-12;

// --- integrate_unicycle.

TEST(IntegrateUnicycle, StraightLine) {
  const BasePose start{1.0, -2.0, kPi / 6};
  const BasePose end = integrate_unicycle(start, {0.4, 0.0}, 2.5);
  // 1 m along yaw 30 deg: (cos, sin)(30 deg) = (sqrt(3)/2, 1/2).
  EXPECT_NEAR(end.x, 1.0 + std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(end.y, -2.0 + 0.5, 1e-15);
  EXPECT_NEAR(end.yaw, kPi / 6, 1e-15);
  const BasePose back = integrate_unicycle(start, {-0.4, 0.0}, 2.5);
  EXPECT_NEAR(back.x, 1.0 - std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(back.y, -2.0 - 0.5, 1e-15);
}

TEST(IntegrateUnicycle, CircleHandValues) {
  // v = 1, ω = 0.5: radius 2, centre 2 m to the left of the start (0, 2).
  const BaseCommand command{1.0, 0.5};
  const BasePose start{0.0, 0.0, 0.0};
  const BasePose quarter = integrate_unicycle(start, command, kPi);  // quarter turn: pi/2 / 0.5 s
  EXPECT_NEAR(quarter.x, 2.0, 1e-14);
  EXPECT_NEAR(quarter.y, 2.0, 1e-14);
  EXPECT_NEAR(quarter.yaw, kPi / 2, 1e-14);
  const BasePose half = integrate_unicycle(start, command, 2 * kPi);
  EXPECT_NEAR(half.x, 0.0, 1e-14);
  EXPECT_NEAR(half.y, 4.0, 1e-14);
  EXPECT_NEAR(std::abs(half.yaw), kPi, 1e-14);
  const BasePose full = integrate_unicycle(start, command, 4 * kPi);
  EXPECT_NEAR(full.x, 0.0, 1e-14);
  EXPECT_NEAR(full.y, 0.0, 1e-14);
  EXPECT_NEAR(full.yaw, 0.0, 1e-14);
  // Clockwise: centre on the right.
  const BasePose right = integrate_unicycle(start, {1.0, -0.5}, kPi);
  EXPECT_NEAR(right.x, 2.0, 1e-14);
  EXPECT_NEAR(right.y, -2.0, 1e-14);
  EXPECT_NEAR(right.yaw, -kPi / 2, 1e-14);
}

TEST(IntegrateUnicycle, FullCircleInSmallStepsReturnsToStart) {
  const BasePose start{0.3, -0.7, 2.0};
  const double v = 0.5;
  const double omega = kPi / 10;  // 2000 steps of 0.01 s make 2 pi
  BasePose pose = start;
  double farthest = 0.0;
  for (int i = 0; i < 2000; ++i) {
    pose = integrate_unicycle(pose, {v, omega}, kDt);
    farthest = std::max(farthest, std::hypot(pose.x - start.x, pose.y - start.y));
  }
  EXPECT_NEAR(pose.x, start.x, 1e-12);
  EXPECT_NEAR(pose.y, start.y, 1e-12);
  EXPECT_NEAR(wrap_angle(pose.yaw - start.yaw), 0.0, 1e-12);
  // The farthest point is the diameter 2 v / ω (within one step's chord).
  EXPECT_NEAR(farthest, 2 * v / omega, v * kDt);
}

TEST(IntegrateUnicycle, SmallOmegaIsContinuous) {
  const BasePose start{0.0, 0.0, 0.0};
  // ω = 1e-12 over 1 s at 1 m/s: x = sin(ω)/ω = 1, y = (1 − cos ω)/ω = ω/2.
  const BasePose tiny = integrate_unicycle(start, {1.0, 1e-12}, 1.0);
  EXPECT_NEAR(tiny.x, 1.0, 1e-15);
  EXPECT_NEAR(tiny.y, 0.5e-12, 1e-20);
  EXPECT_NEAR(tiny.yaw, 1e-12, 1e-24);
  // Across the series bound (|ω dt/2| = 1e-4 here) against the closed form in long double.
  for (double omega : {1.9e-4, 1.99999e-4, 2.0e-4, 2.00001e-4, 2.1e-4, 1e-3, 1e-2}) {
    const BasePose pose = integrate_unicycle({0.0, 0.0, 0.4}, {2.0, omega}, 1.0);
    const long double w = omega;
    const long double x = 2.0L / w * (std::sin(0.4L + w) - std::sin(0.4L));
    const long double y = -2.0L / w * (std::cos(0.4L + w) - std::cos(0.4L));
    EXPECT_NEAR(pose.x, static_cast<double>(x), 1e-14) << omega;
    EXPECT_NEAR(pose.y, static_cast<double>(y), 1e-14) << omega;
  }
}

TEST(IntegrateUnicycle, WrapsYawAndZeroDtIsIdentity) {
  const BasePose pose = integrate_unicycle({0.0, 0.0, 3.0}, {0.0, 1.0}, 0.5);
  EXPECT_NEAR(pose.yaw, 3.5 - 2 * kPi, 1e-15);
  const BasePose same = integrate_unicycle({1.0, 2.0, 0.5}, {0.3, 0.7}, 0.0);
  EXPECT_EQ(same.x, 1.0);
  EXPECT_EQ(same.y, 2.0);
  EXPECT_EQ(same.yaw, 0.5);
}

// --- Closed-loop simulation.

// A circular obstacle (m, W) in the plane.
struct Disc {
  double x;
  double y;
  double radius;
};

// The base as a disc of this radius (m) around its pose's origin.
constexpr double kBaseRadius = 0.4;

// The base–obstacle pair by circle geometry: distance between the centres
// minus the radii, witnesses on the centre line, normal base to obstacle.
BaseRepulsion disc_pair(const BasePose& pose, const Disc& disc) {
  const Eigen::Vector3d c_base(pose.x, pose.y, 0.0);
  const Eigen::Vector3d c_obstacle(disc.x, disc.y, 0.0);
  const Eigen::Vector3d n = (c_obstacle - c_base).normalized();
  BaseRepulsion r;
  r.distance = (c_obstacle - c_base).norm() - kBaseRadius - disc.radius;
  r.p_W_base = c_base + kBaseRadius * n;
  r.p_W_obstacle = c_obstacle - disc.radius * n;
  r.n_W_base_to_obstacle = n;
  return r;
}

struct SimRun {
  int steps_to_reach = -1;      // first step with status kReached, -1 if never
  double position_error = 0.0;  // at the end (m)
  double angle_error = 0.0;     // at the end (rad)
  double worst_after_reach_position = 0.0;
  double worst_after_reach_angle = 0.0;
  double min_clearance = INFINITY;
  double angle_travelled = 0.0;  // Σ |ω| dt (rad)
  double min_linear = 0.0;       // most negative v (m/s)
  double min_y = INFINITY;       // extent of the path across the x axis (m)
  double max_y = -INFINITY;
  bool limits_kept = true;
  bool stopped_at_end = false;
  std::string first_violation;
};

// Drives the exact unicycle from start toward goal for up to kMaxSteps, then
// `hold_steps` more after reaching, checking every command against the limits.
SimRun simulate(BaseController& controller, const BasePose& start, const BasePose& goal,
                const std::vector<Disc>& obstacles = {}, int hold_steps = 300) {
  const BaseControllerParameters& p = controller.parameters();
  controller.reset();
  SimRun run;
  BasePose pose = start;
  BaseCommand previous;
  std::vector<BaseRepulsion> repulsions(obstacles.size());
  int held = 0;
  for (int step = 0; step < kMaxSteps + hold_steps && (run.steps_to_reach < 0 || held < hold_steps); ++step) {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      repulsions[i] = disc_pair(pose, obstacles[i]);
      run.min_clearance = std::min(run.min_clearance, repulsions[i].distance);
    }
    const BaseCommand c = controller.step(pose, goal, repulsions.data(), static_cast<int>(repulsions.size()), kDt);
    const bool within = std::abs(c.linear) <= p.max_linear_velocity + kLimitSlack &&
                        std::abs(c.angular) <= p.max_angular_velocity + kLimitSlack &&
                        std::abs(c.linear - previous.linear) <= p.max_linear_acceleration * kDt + kLimitSlack &&
                        std::abs(c.angular - previous.angular) <= p.max_angular_acceleration * kDt + kLimitSlack;
    if (!within && run.limits_kept) {
      run.limits_kept = false;
      run.first_violation = "step " + std::to_string(step) + ": v " + std::to_string(c.linear) + " w " +
                            std::to_string(c.angular) + " prev v " + std::to_string(previous.linear) + " prev w " +
                            std::to_string(previous.angular);
    }
    run.min_linear = std::min(run.min_linear, c.linear);
    run.angle_travelled += std::abs(c.angular) * kDt;
    previous = c;
    pose = integrate_unicycle(pose, c, kDt);
    run.min_y = std::min(run.min_y, pose.y);
    run.max_y = std::max(run.max_y, pose.y);

    const double position_error = std::hypot(goal.x - pose.x, goal.y - pose.y);
    const double angle_error = std::abs(wrap_angle(goal.yaw - pose.yaw));
    if (run.steps_to_reach < 0 && controller.status() == BaseControllerStatus::kReached) run.steps_to_reach = step + 1;
    if (run.steps_to_reach >= 0) {
      ++held;
      run.worst_after_reach_position = std::max(run.worst_after_reach_position, position_error);
      run.worst_after_reach_angle = std::max(run.worst_after_reach_angle, angle_error);
    }
    run.position_error = position_error;
    run.angle_error = angle_error;
    run.stopped_at_end = c.linear == 0.0 && c.angular == 0.0;
  }
  return run;
}

std::string describe(const BasePose& start, const BasePose& goal) {
  char text[160];
  std::snprintf(text, sizeof text, "start (%.2f, %.2f, %.3f) goal (%.2f, %.2f, %.3f)", start.x, start.y, start.yaw,
                goal.x, goal.y, goal.yaw);
  return text;
}

TEST(BaseController, ReachesGoalsFromAGridOfStarts) {
  BaseController controller;
  const BaseControllerParameters& p = controller.parameters();
  std::vector<std::pair<BasePose, BasePose>> cases;
  const std::vector<BasePose> goals = {{0.0, 0.0, 0.0}, {1.5, -0.5, 2.0}, {-1.0, 1.0, -3.0}, {0.2, 0.1, kPi}};
  for (const BasePose& goal : goals) {
    for (double x : {-2.0, 0.0, 2.0}) {
      for (double y : {-2.0, 0.0, 2.0}) {
        for (double yaw : {0.0, kPi / 2, kPi, -kPi / 2, 0.7}) cases.push_back({{x, y, yaw}, goal});
      }
    }
    // Same position, other yaws (180 deg both ways, and a small one).
    for (double turn : {kPi, -kPi + 1e-9, kPi / 2, -2.5, 0.05}) {
      cases.push_back({{goal.x, goal.y, wrap_angle(goal.yaw + turn)}, goal});
    }
    // Goal just behind, straight and slightly off the axis, and just ahead.
    const double c = std::cos(goal.yaw), s = std::sin(goal.yaw);
    cases.push_back({{goal.x + 0.5 * c, goal.y + 0.5 * s, goal.yaw}, goal});
    cases.push_back({{goal.x + 1.0 * c - 0.1 * s, goal.y + 1.0 * s + 0.1 * c, goal.yaw}, goal});
    cases.push_back({{goal.x - 0.3 * c, goal.y - 0.3 * s, goal.yaw}, goal});
    cases.push_back({{goal.x + 0.02 * s, goal.y - 0.02 * c, goal.yaw}, goal});  // 2 cm to the side
  }

  int worst_steps = 0;
  long total_steps = 0;
  double worst_position = 0.0, worst_angle = 0.0;
  for (const auto& [start, goal] : cases) {
    SCOPED_TRACE(describe(start, goal));
    const SimRun run = simulate(controller, start, goal);
    ASSERT_GE(run.steps_to_reach, 0) << "not reached; position error " << run.position_error << " angle error "
                                     << run.angle_error;
    EXPECT_TRUE(run.limits_kept) << run.first_violation;
    EXPECT_LE(run.worst_after_reach_position, p.position_tolerance);
    EXPECT_LE(run.worst_after_reach_angle, p.angle_tolerance);
    EXPECT_TRUE(run.stopped_at_end);
    worst_steps = std::max(worst_steps, run.steps_to_reach);
    total_steps += run.steps_to_reach;
    worst_position = std::max(worst_position, run.worst_after_reach_position);
    worst_angle = std::max(worst_angle, run.worst_after_reach_angle);
  }
  std::printf(
      "[ figures  ] %zu goal runs: steps to reach mean %.0f, worst %d (%.2f s); worst error after reach "
      "%.2e m, %.2e rad\n",
      cases.size(), static_cast<double>(total_steps) / cases.size(), worst_steps, worst_steps * kDt, worst_position,
      worst_angle);
}

TEST(BaseController, GoalBehindIsReachedByReversingWithoutTurning) {
  BaseController controller;
  const SimRun run = simulate(controller, {0.0, 0.0, 0.0}, {-1.5, 0.0, 0.0});
  ASSERT_GE(run.steps_to_reach, 0);
  EXPECT_LT(run.min_linear, -0.4);        // it reversed, near full speed
  EXPECT_LT(run.angle_travelled, 1e-12);  // straight behind: no turn at all
  EXPECT_TRUE(run.limits_kept) << run.first_violation;
  // 40 deg off the rear axis: still reverses, turning far less than a U-turn.
  const SimRun off = simulate(controller, {0.0, 0.0, 0.0}, {-1.5, -1.26, 0.0});
  ASSERT_GE(off.steps_to_reach, 0);
  EXPECT_LT(off.min_linear, -0.2);
  EXPECT_LT(off.angle_travelled, 2 * 0.7 + 0.2);  // out to the heading and back, not pi
}

TEST(BaseController, WrapTurnsTheShortWay) {
  BaseController controller;
  const SimRun run = simulate(controller, {0.0, 0.0, -kPi + 0.01}, {0.0, 0.0, kPi - 0.01});
  ASSERT_GE(run.steps_to_reach, 0);
  EXPECT_LT(run.angle_travelled, 0.1);
  EXPECT_LE(run.angle_error, controller.parameters().angle_tolerance);
  std::printf("[ figures  ] wrap: angle travelled %.4f rad in %d steps\n", run.angle_travelled, run.steps_to_reach);
}

TEST(BaseController, AvoidsADiscOnAndNearTheLineToTheGoal) {
  BaseController controller;
  const BasePose start{0.0, 0.0, 0.0};
  const BasePose goal{4.0, 0.0, 0.0};
  for (const double offset : {0.1, 0.0, -0.1, 0.02}) {
    SCOPED_TRACE("obstacle offset " + std::to_string(offset));
    const std::vector<Disc> obstacles = {{2.0, offset, 0.3}};
    const SimRun run = simulate(controller, start, goal, obstacles);
    ASSERT_GE(run.steps_to_reach, 0) << "stuck; position error " << run.position_error;
    EXPECT_LE(run.position_error, 0.02);
    EXPECT_LE(run.angle_error, 2.0 * kPi / 180);
    EXPECT_GT(run.min_clearance, 0.0);
    EXPECT_TRUE(run.limits_kept) << run.first_violation;
    EXPECT_TRUE(run.stopped_at_end);
    // It passes on the side away from the disc's centre; dead ahead, on the right
    // (the disc on its left), by the counter-clockwise rotation of the push.
    if (offset >= 0.0) {
      EXPECT_LT(run.min_y, -0.3);
      EXPECT_LT(run.max_y, 0.01);
    } else {
      EXPECT_GT(run.max_y, 0.3);
      EXPECT_GT(run.min_y, -0.01);
    }
    std::printf(
        "[ figures  ] disc at offset %+.2f m: reached in %d steps (%.2f s), min clearance %.3f m, final "
        "error %.2e m %.2e rad\n",
        offset, run.steps_to_reach, run.steps_to_reach * kDt, run.min_clearance, run.position_error, run.angle_error);
  }
}

TEST(BaseController, PlainFieldStallsOnTheLine) {
  // The documented local minimum, as a check that the test scene has one.
  BaseControllerParameters plain;
  plain.tangential_angle = 0.0;
  BaseController controller(plain);
  const SimRun run = simulate(controller, {0.0, 0.0, 0.0}, {4.0, 0.0, 0.0}, {{2.0, 0.0, 0.3}}, 0);
  EXPECT_LT(run.steps_to_reach, 0);
  EXPECT_GT(run.position_error, 1.0);
  EXPECT_GT(run.min_clearance, 0.0);
}

// --- The field against Khatib's formula by hand.

// Push speed (m/s) at distance d for the default η = 0.05, d0 = 0.6.
double khatib(double d) { return 0.05 * (1.0 / d - 1.0 / 0.6) / (d * d); }

BaseRepulsion point_pair(const Eigen::Vector3d& p_base, const Eigen::Vector3d& p_obstacle) {
  BaseRepulsion r;
  r.distance = (p_obstacle - p_base).norm();
  r.p_W_base = p_base;
  r.p_W_obstacle = p_obstacle;
  r.n_W_base_to_obstacle = (p_obstacle - p_base).normalized();
  return r;
}

TEST(BaseController, FieldMatchesKhatibWithTheTangentialRotation) {
  BaseController controller;
  const double delta = controller.parameters().tangential_angle;
  const BasePose pose{0.0, 0.0, 0.0};
  const BasePose goal{4.0, 0.0, 0.0};  // attraction 4 m/s, capped at 0.5 along +x

  // Dead ahead at 0.3 m: push (−1, 0) rotated counter-clockwise by δ.
  BaseRepulsion ahead = point_pair({0, 0, 0}, {0.3, 0, 0});
  controller.step(pose, goal, &ahead, 1, kDt);
  EXPECT_NEAR(controller.last_field().x(), 0.5 - khatib(0.3) * std::cos(delta), 1e-12);
  EXPECT_NEAR(controller.last_field().y(), -khatib(0.3) * std::sin(delta), 1e-12);

  // Slightly left of the line: push (−0.3, −0.03)/|.| rotated toward the goal side (counter-clockwise).
  const double n = std::hypot(0.3, 0.03);
  const double sx = -0.3 / n, sy = -0.03 / n;
  BaseRepulsion left = point_pair({0, 0, 0}, {0.3, 0.03, 0});
  controller.reset();
  controller.step(pose, goal, &left, 1, kDt);
  const double m = khatib(n);
  EXPECT_NEAR(controller.last_field().x(), 0.5 + m * (std::cos(delta) * sx - std::sin(delta) * sy), 1e-12);
  EXPECT_NEAR(controller.last_field().y(), m * (std::sin(delta) * sx + std::cos(delta) * sy), 1e-12);
  // Mirrored: clockwise, the mirror image.
  BaseRepulsion right = point_pair({0, 0, 0}, {0.3, -0.03, 0});
  controller.reset();
  controller.step(pose, goal, &right, 1, kDt);
  EXPECT_NEAR(controller.last_field().x(), 0.5 + m * (std::cos(delta) * sx - std::sin(delta) * sy), 1e-12);
  EXPECT_NEAR(controller.last_field().y(), -m * (std::sin(delta) * sx + std::cos(delta) * sy), 1e-12);

  // Only the horizontal part of a slanted push acts: 45 deg down gives 1/sqrt(2) of it.
  BaseRepulsion slanted = point_pair({0, 0, 0}, {0.3, 0, 0.3});
  controller.reset();
  controller.step({0, 0, 0}, {0, -4, 0}, &slanted, 1,
                  kDt);  // goal along −y: push (−1, 0) turned counter-clockwise, toward it
  const double ms = khatib(0.3 * std::sqrt(2.0)) / std::sqrt(2.0);
  EXPECT_NEAR(controller.last_field().x(), -ms * std::cos(delta), 1e-12);
  EXPECT_NEAR(controller.last_field().y(), -0.5 - ms * std::sin(delta), 1e-12);
}

TEST(BaseController, FieldIgnoresFarPairsAndPushesAlongTheNormalInPenetration) {
  BaseController controller;
  const BasePose pose{0.0, 0.0, 0.0};
  const BasePose goal{0.0, 0.3, 0.0};  // attraction (0, 0.3)

  BaseRepulsion far[2];
  far[0] = point_pair({0, 0, 0}, {0.6, 0, 0});  // exactly at the influence distance
  far[1].distance = INFINITY;                   // "no pair": points are NaN
  far[1].p_W_base = far[1].p_W_obstacle = far[1].n_W_base_to_obstacle = Eigen::Vector3d::Constant(NAN);
  controller.step(pose, goal, far, 2, kDt);
  EXPECT_EQ(controller.status(), BaseControllerStatus::kDriving);
  EXPECT_NEAR(controller.last_field().x(), 0.0, 1e-15);
  EXPECT_NEAR(controller.last_field().y(), 0.3, 1e-15);

  // 5 cm deep, obstacle on the −x side: p_obstacle − p_base = d n with n = (−1, 0, 0),
  // so the points point toward the obstacle; the push must be +x (along −n).
  BaseRepulsion deep;
  deep.distance = -0.05;
  deep.n_W_base_to_obstacle = {-1, 0, 0};
  deep.p_W_base = {-0.1, 0, 0};
  deep.p_W_obstacle = deep.p_W_base + deep.distance * deep.n_W_base_to_obstacle;
  controller.reset();
  controller.step(pose, goal, &deep, 1, kDt);
  const double m = khatib(kMinRepulsionDistance);
  // Push (1, 0), goal at +y: cross > 0, counter-clockwise.
  const double delta = controller.parameters().tangential_angle;
  EXPECT_NEAR(controller.last_field().x(), m * std::cos(delta), 1e-9 * m);
  EXPECT_NEAR(controller.last_field().y(), 0.3 + m * std::sin(delta), 1e-9 * m);

  // Touching: coincident points, the normal gives the direction.
  BaseRepulsion touching;
  touching.distance = 0.0;
  touching.p_W_base = touching.p_W_obstacle = {0.1, 0.2, 0.0};
  touching.n_W_base_to_obstacle = {0, -1, 0};  // obstacle below: push +y, toward the goal, cross = 0
  controller.reset();
  controller.step(pose, goal, &touching, 1, kDt);
  EXPECT_NEAR(controller.last_field().x(), -m * std::sin(delta), 1e-9 * m);
  EXPECT_NEAR(controller.last_field().y(), 0.3 + m * std::cos(delta), 1e-9 * m);
  EXPECT_TRUE(std::isfinite(controller.last_command().linear));
}

TEST(BaseController, BaseRepulsionFromMonitorPair) {
  const BaseRepulsion none = base_repulsion(MonitorPair{});
  EXPECT_EQ(none.distance, INFINITY);
  MonitorPair pair;
  pair.pair_class = PairClass::kBaseObstacle;
  pair.a.kind = BodyKind::kLink;
  pair.b.kind = BodyKind::kObstacle;
  pair.result.distance = 0.25;
  pair.result.p_WA = {1, 2, 0.1};
  pair.result.p_WB = {1.25, 2, 0.1};
  pair.result.n_AB_W = {1, 0, 0};
  const BaseRepulsion r = base_repulsion(pair);
  EXPECT_EQ(r.distance, 0.25);
  EXPECT_EQ(r.p_W_base, pair.result.p_WA);
  EXPECT_EQ(r.p_W_obstacle, pair.result.p_WB);
  EXPECT_EQ(r.n_W_base_to_obstacle, pair.result.n_AB_W);
}

// --- Degenerate inputs.

TEST(BaseController, PoseOnGoalGivesZeroAndReached) {
  BaseController controller;
  const BasePose goal{1.0, -1.0, 0.4};
  const BaseCommand c = controller.step(goal, goal, nullptr, 0, kDt);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
  EXPECT_TRUE(controller.reached(goal, goal));
  EXPECT_EQ(controller.status(), BaseControllerStatus::kReached);
  // Reached decelerates within the limits from a moving start.
  controller.reset({0.3, -0.5});
  const BaseCommand braking = controller.step(goal, goal, nullptr, 0, kDt);
  EXPECT_NEAR(braking.linear, 0.3 - 0.5 * kDt, 1e-15);
  EXPECT_NEAR(braking.angular, -0.5 + 2.0 * kDt, 1e-15);
}

TEST(BaseController, NonFiniteInputGivesZeroCommand) {
  BaseController controller;
  const BasePose goal{1.0, 0.0, 0.0};
  BaseRepulsion bad = point_pair({0, 0, 0}, {0.2, 0, 0});
  bad.p_W_obstacle.x() = NAN;
  BaseRepulsion nan_distance = point_pair({0, 0, 0}, {0.2, 0, 0});
  nan_distance.distance = NAN;
  struct Case {
    const char* name;
    BasePose pose;
    BasePose goal;
    const BaseRepulsion* repulsions;
    int count;
    double dt;
  };
  const Case cases[] = {
      {"NaN pose", {NAN, 0, 0}, goal, nullptr, 0, kDt},         {"inf yaw", {0, 0, INFINITY}, goal, nullptr, 0, kDt},
      {"NaN goal", {0, 0, 0}, {1, NAN, 0}, nullptr, 0, kDt},    {"NaN dt", {0, 0, 0}, goal, nullptr, 0, NAN},
      {"negative dt", {0, 0, 0}, goal, nullptr, 0, -kDt},       {"NaN witness", {0, 0, 0}, goal, &bad, 1, kDt},
      {"NaN distance", {0, 0, 0}, goal, &nan_distance, 1, kDt}, {"negative count", {0, 0, 0}, goal, &bad, -1, kDt},
      {"null repulsions", {0, 0, 0}, goal, nullptr, 2, kDt},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    controller.reset({0.2, 0.1});
    const BaseCommand command = controller.step(c.pose, c.goal, c.repulsions, c.count, c.dt);
    EXPECT_EQ(command.linear, 0.0);
    EXPECT_EQ(command.angular, 0.0);
    EXPECT_EQ(controller.status(), BaseControllerStatus::kInvalidInput);
    EXPECT_TRUE(controller.last_field().allFinite());
    // And it recovers on the next good step.
    const BaseCommand next = controller.step({0, 0, 0}, goal, nullptr, 0, kDt);
    EXPECT_GT(next.linear, 0.0);
    EXPECT_EQ(controller.status(), BaseControllerStatus::kDriving);
  }
  EXPECT_FALSE(controller.reached({NAN, 0, 0}, goal));
}

TEST(BaseController, ZeroDtChangesNothing) {
  BaseController controller;
  controller.reset({0.2, -0.1});
  const BaseCommand c = controller.step({0, 0, 0}, {3, 3, 0}, nullptr, 0, 0.0);
  EXPECT_EQ(c.linear, 0.2);
  EXPECT_EQ(c.angular, -0.1);
  EXPECT_EQ(controller.last_command().linear, 0.2);
  EXPECT_EQ(controller.status(), BaseControllerStatus::kDriving);
}

TEST(BaseController, ResetSanitisesAndDirectionHasHysteresis) {
  BaseController controller;
  controller.reset({NAN, INFINITY});
  EXPECT_EQ(controller.last_command().linear, 0.0);
  EXPECT_EQ(controller.last_command().angular, 0.0);
  // Goal at 100 deg from the heading, within the hysteresis band: keeps forwards...
  const double a = kPi / 2 + 0.5 * kDirectionHysteresis;
  controller.step({0, 0, 0}, {2 * std::cos(a), 2 * std::sin(a), 0}, nullptr, 0, kDt);
  EXPECT_FALSE(controller.driving_backwards());
  // ...past it, reverses; and back inside the band, keeps reversing.
  const double b = kPi / 2 + 1.5 * kDirectionHysteresis;
  controller.step({0, 0, 0}, {2 * std::cos(b), 2 * std::sin(b), 0}, nullptr, 0, kDt);
  EXPECT_TRUE(controller.driving_backwards());
  controller.step({0, 0, 0}, {2 * std::cos(a), 2 * std::sin(a), 0}, nullptr, 0, kDt);
  EXPECT_TRUE(controller.driving_backwards());
  const double c = kPi / 2 - 1.5 * kDirectionHysteresis;
  controller.step({0, 0, 0}, {2 * std::cos(c), 2 * std::sin(c), 0}, nullptr, 0, kDt);
  EXPECT_FALSE(controller.driving_backwards());
}

TEST(BaseController, ConstructorNamesTheField) {
  using Setter = void (*)(BaseControllerParameters&, double);
  struct Field {
    const char* name;
    Setter set;
    bool zero_allowed;
  };
  const Field fields[] = {
      {"attraction_gain", [](BaseControllerParameters& p, double v) { p.attraction_gain = v; }, false},
      {"repulsion_gain", [](BaseControllerParameters& p, double v) { p.repulsion_gain = v; }, false},
      {"influence_distance", [](BaseControllerParameters& p, double v) { p.influence_distance = v; }, false},
      {"heading_gain", [](BaseControllerParameters& p, double v) { p.heading_gain = v; }, false},
      {"max_linear_velocity", [](BaseControllerParameters& p, double v) { p.max_linear_velocity = v; }, false},
      {"max_angular_velocity", [](BaseControllerParameters& p, double v) { p.max_angular_velocity = v; }, false},
      {"max_linear_acceleration", [](BaseControllerParameters& p, double v) { p.max_linear_acceleration = v; }, false},
      {"max_angular_acceleration", [](BaseControllerParameters& p, double v) { p.max_angular_acceleration = v; },
       false},
      {"position_tolerance", [](BaseControllerParameters& p, double v) { p.position_tolerance = v; }, true},
      {"angle_tolerance", [](BaseControllerParameters& p, double v) { p.angle_tolerance = v; }, true},
      {"final_approach_distance", [](BaseControllerParameters& p, double v) { p.final_approach_distance = v; }, true},
      {"tangential_angle", [](BaseControllerParameters& p, double v) { p.tangential_angle = v; }, true},
  };
  for (const Field& f : fields) {
    SCOPED_TRACE(f.name);
    for (double bad : {-1.0, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
      testing::expect_throw_naming<std::invalid_argument>(
          [&] {
            BaseControllerParameters p;
            f.set(p, bad);
            BaseController controller(p);
          },
          {f.name});
    }
    BaseControllerParameters zero;
    f.set(zero, 0.0);
    if (f.zero_allowed) {
      EXPECT_NO_THROW(BaseController{zero});
    } else {
      testing::expect_throw_naming<std::invalid_argument>([&] { BaseController controller(zero); }, {f.name});
    }
  }
  BaseControllerParameters wide;
  wide.tangential_angle = kPi / 2;
  testing::expect_throw_naming<std::invalid_argument>([&] { BaseController controller(wide); }, {"tangential_angle"});
}

TEST(BaseController, StepDoesNotAllocate) {
  BaseController controller;
  std::vector<BaseRepulsion> repulsions = {point_pair({0, 0, 0}, {0.3, 0.1, 0}), point_pair({0, 0, 0}, {-2, 0, 0})};
  BasePose pose{0.0, 0.0, 0.3};
  const BasePose goal{2.0, 1.0, -1.0};
  testing::g_allocations = 0;
  testing::g_counting = true;
  for (int i = 0; i < 500; ++i) {
    const BaseCommand c = controller.step(pose, goal, repulsions.data(), 2, kDt);
    pose = integrate_unicycle(pose, c, kDt);
  }
  controller.step({NAN, 0, 0}, goal, nullptr, 0, kDt);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
}

}  // namespace
}  // namespace clearance
