// The collision monitor on robots/dual_arm_box.urdf under random sequences of
// obstacle changes, updates and queries, against the brute-force oracle of
// tests/support/monitor_oracle.h (its own forward kinematics, pair list and
// grouping by the link-name prefixes "left_" and "right_"; nothing from the
// monitor).
//
// Input: up to kMaxOps operations, one byte each choosing among add / move /
// remove obstacle (shapes within 3 m of the origin, sizes to 0.5 m, any of
// the four types), update(q within the joint limits, or with a NaN, base
// pose) and a query compared with the oracle: closest_by_class, closest,
// closest_per_link, and pairs_within with OutCapacity::kFixed (a small
// capacity, so truncation is exercised). Any disagreement beyond kTolerance
// is a finding, and so is any difference, bit for bit, between the class
// minima and those of a twin monitor given the same operations but never
// queried (queries start from the last answers: they must not change them).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "fuzz_support.h"
#include "support/monitor_answers.h"
#include "support/monitor_oracle.h"

namespace {

using clearance::fuzz::ByteReader;
using clearance::fuzz::finding;

constexpr int kMaxOps = 48;
constexpr int kMaxObstacles = 12;
// The monitor and the oracle place the elements by different forward
// kinematics: their distances differ by rounding (~1e-15 m here).
constexpr double kTolerance = 1e-9;

const clearance::RobotModel& model() {
  static const clearance::RobotModel m = clearance::load_urdf(CLEARANCE_DUAL_ARM_URDF);
  return m;
}

const std::vector<int>& arms() {
  static const std::vector<int> a = clearance::testing::arms_by_prefix(model(), {"left_", "right_"});
  return a;
}

clearance::Shape decode_obstacle(ByteReader& in) {
  const auto coordinate = [&] { return in.bounded(3.0, false); };
  const auto size = [&] { return in.bounded(0.5, true); };
  switch (in.u8() % 4) {
    case 0: {
      const Eigen::Vector3d c(coordinate(), coordinate(), coordinate());
      return clearance::Sphere(c, size());
    }
    case 1: {
      const Eigen::Vector3d p(coordinate(), coordinate(), coordinate());
      const Eigen::Vector3d q(coordinate(), coordinate(), coordinate());
      return clearance::Capsule(p, q, size());
    }
    case 2: {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      const double angle = in.bounded(4.0, false);
      Eigen::Vector3d axis(in.bounded(1.0, false), in.bounded(1.0, false), in.bounded(1.0, false));
      if (!(axis.norm() > 1e-3)) axis = Eigen::Vector3d::UnitZ();
      X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
      X.translation() = Eigen::Vector3d(coordinate(), coordinate(), coordinate());
      const double hx = size();
      const double hy = size();
      const double hz = size();
      return clearance::Box(X, Eigen::Vector3d(hx, hy, hz));
    }
    default: {
      Eigen::Vector3d n(in.bounded(1.0, false), in.bounded(1.0, false), in.bounded(1.0, false));
      if (n.isZero()) n = Eigen::Vector3d::UnitZ();
      return clearance::Halfspace(n, in.bounded(3.0, false));
    }
  }
}

bool near(double have, double want) {
  if (std::isinf(want) || std::isinf(have)) return have == want;
  return std::abs(have - want) <= kTolerance;
}

std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

struct Scene {
  clearance::Monitor monitor{model()};
  clearance::Monitor twin{model()};                // the same operations, never queried
  std::vector<clearance::ObstacleHandle> handles;  // in the order they were added, live ones
  std::vector<clearance::Shape> shapes;            // handles[i]'s shape
  Eigen::VectorXd q = model().home_configuration();
  clearance::BasePose base;
  std::vector<clearance::MonitorPair> per_link;
  std::vector<clearance::MonitorPair> within;

  /// The obstacles, base pose and q, to 17 digits, for a finding's report.
  std::string describe_scene() const {
    std::ostringstream out;
    out.precision(17);
    out << "base (" << base.x << ", " << base.y << ", " << base.yaw << "), q [" << q.transpose() << "], obstacles:";
    for (const clearance::Shape& shape : shapes) {
      std::visit(
          [&](const auto& o) {
            using T = std::decay_t<decltype(o)>;
            if constexpr (std::is_same_v<T, clearance::Sphere>) {
              out << " Sphere(c " << o.p_WC.transpose() << ", r " << o.radius << ")";
            } else if constexpr (std::is_same_v<T, clearance::Capsule>) {
              out << " Capsule(p " << o.p_WP.transpose() << ", q " << o.p_WQ.transpose() << ", r " << o.radius << ")";
            } else if constexpr (std::is_same_v<T, clearance::Box>) {
              out << " Box(R " << o.X_WB.linear().reshaped().transpose() << ", t " << o.X_WB.translation().transpose()
                  << ", h " << o.half_extents.transpose() << ")";
            } else {
              out << " Halfspace(n " << o.n_W.transpose() << ", offset " << o.offset << ")";
            }
          },
          shape);
    }
    return out.str();
  }

  void compare(double range, std::size_t capacity) {
    const auto oracle = clearance::testing::oracle_distances(
        model(), arms(), q, clearance::testing::oracle_base_pose(base.x, base.y, base.yaw), shapes);
    const auto want = clearance::testing::oracle_minimums(oracle);
    const clearance::ClassMinimums have = monitor.closest_by_class();
    const clearance::Monitor cold = twin;
    const clearance::ClassMinimums fresh = cold.closest_by_class();
    for (int c = 0; c < clearance::kNumPairClasses; ++c) {
      if (!clearance::testing::same_answer(have[static_cast<std::size_t>(c)], fresh[static_cast<std::size_t>(c)])) {
        finding(std::string("closest_by_class ") + clearance::pair_class_name(static_cast<clearance::PairClass>(c)) +
                ": a never-queried twin answers " + number(fresh[static_cast<std::size_t>(c)].distance()) +
                ", the monitor " + number(have[static_cast<std::size_t>(c)].distance()) + "; " + describe_scene());
      }
    }
    double overall = std::numeric_limits<double>::infinity();
    for (int c = 0; c < clearance::kNumPairClasses; ++c) {
      const auto i = static_cast<std::size_t>(c);
      const char* name = clearance::pair_class_name(static_cast<clearance::PairClass>(c));
      if (!near(have[i].distance(), want[i])) {
        finding(std::string("closest_by_class ") + name + ": monitor " + number(have[i].distance()) + ", oracle " +
                number(want[i]) + "; " + describe_scene());
      }
      if (have[i].found() != std::isfinite(want[i])) finding(std::string("closest_by_class ") + name + ": found()");
      if (have[i].found() && have[i].pair_class != static_cast<clearance::PairClass>(c)) {
        finding(std::string("closest_by_class ") + name + ": the pair's class");
      }
      overall = std::min(overall, want[i]);
    }
    if (!near(monitor.closest().distance(), overall)) {
      finding("closest(): monitor " + number(monitor.closest().distance()) + ", oracle " + number(overall));
    }
    const std::vector<double> want_per_link = clearance::testing::oracle_per_link_minimums(model(), oracle);
    monitor.closest_per_link(per_link);
    if (per_link.size() != want_per_link.size()) finding("closest_per_link: size");
    for (std::size_t l = 0; l < per_link.size(); ++l) {
      const clearance::MonitorPair& p = per_link[l];
      const std::string& link = model().links()[l].name;
      if (std::isfinite(want_per_link[l]) ? !near(p.distance(), want_per_link[l]) : p.found()) {
        finding("closest_per_link " + link + ": monitor " + number(p.distance()) + ", oracle " +
                number(want_per_link[l]));
      }
      if (p.found() && p.a.link != static_cast<int>(l)) finding("closest_per_link " + link + ": body a is another link");
    }
    // pairs_within, kFixed: the count is every pair within range (those
    // within the tolerance of it may go either way), out keeps the closest.
    within.clear();
    within.reserve(capacity);
    within.shrink_to_fit();
    within.reserve(capacity);
    const std::size_t cap = within.capacity();
    const std::size_t count = monitor.pairs_within(range, within, clearance::Monitor::OutCapacity::kFixed);
    std::vector<double> sorted;
    std::size_t surely = 0;
    std::size_t maybe = 0;
    for (const clearance::testing::OracleDistance& d : oracle) {
      surely += d.distance <= range - kTolerance;
      maybe += d.distance <= range + kTolerance;
      sorted.push_back(d.distance);
    }
    std::sort(sorted.begin(), sorted.end());
    if (count < surely || count > maybe) {
      finding("pairs_within(" + number(range) + "): count " + std::to_string(count) + ", oracle " +
              std::to_string(surely) + " to " + std::to_string(maybe));
    }
    if (within.capacity() != cap) finding("pairs_within kFixed grew its buffer");
    if (within.size() != std::min(count, cap)) {
      finding("pairs_within: kept " + std::to_string(within.size()) + " of " + std::to_string(count) +
              " with capacity " + std::to_string(cap));
    }
    for (const clearance::MonitorPair& p : within) {
      if (!(p.distance() <= range + kTolerance)) finding("pairs_within: a pair beyond the range");
      // Truncated: every kept pair among the cap closest.
      if (within.size() < count && !(p.distance() <= sorted[within.size() - 1] + kTolerance)) {
        finding("pairs_within kFixed: kept a pair that is not among the closest");
      }
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  Scene scene;
  for (int op = 0; op < kMaxOps && !in.empty(); ++op) {
    const std::uint8_t code = in.u8();
    switch (code % 6) {
      case 0: {  // add
        clearance::Shape shape;
        try {
          shape = decode_obstacle(in);
        } catch (const std::invalid_argument&) {
          break;
        }
        if (static_cast<int>(scene.handles.size()) >= kMaxObstacles) break;
        scene.handles.push_back(scene.monitor.add_obstacle(shape));
        if (scene.twin.add_obstacle(shape) != scene.handles.back()) finding("the twin's obstacle handle differs");
        scene.shapes.push_back(shape);
        break;
      }
      case 1: {  // move
        if (scene.handles.empty()) break;
        const std::size_t i = in.u8() % scene.handles.size();
        clearance::Shape shape;
        try {
          shape = decode_obstacle(in);
        } catch (const std::invalid_argument&) {
          break;
        }
        scene.monitor.move_obstacle(scene.handles[i], shape);
        scene.twin.move_obstacle(scene.handles[i], shape);
        scene.shapes[i] = shape;
        break;
      }
      case 2: {  // remove
        if (scene.handles.empty()) break;
        const std::size_t i = in.u8() % scene.handles.size();
        scene.monitor.remove_obstacle(scene.handles[i]);
        scene.twin.remove_obstacle(scene.handles[i]);
        scene.handles.erase(scene.handles.begin() + static_cast<std::ptrdiff_t>(i));
        scene.shapes.erase(scene.shapes.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
      case 3: {  // update
        Eigen::VectorXd q = scene.q;
        const clearance::RobotModel& m = model();
        for (int j = 0; j < m.num_positions(); ++j) {
          const std::uint8_t b = in.u8();
          if (b == 0) continue;  // keep this joint
          const clearance::JointLimits& lim = m.joints()[static_cast<std::size_t>(m.joint_of_position(j))].limits;
          const double lo = std::isfinite(lim.lower) ? lim.lower : -3.14159;
          const double hi = std::isfinite(lim.upper) ? lim.upper : 3.14159;
          q[j] = b == 255 ? std::numeric_limits<double>::quiet_NaN() : lo + (hi - lo) * (b - 1) / 253.0;
        }
        const clearance::BasePose base{in.bounded(2.0, false), in.bounded(2.0, false), in.bounded(4.0, false)};
        const clearance::KinematicsStatus status = scene.monitor.update(q, base);
        if (scene.twin.update(q, base) != status) finding("the twin's update status differs");
        const bool finite = q.allFinite();
        if ((status == clearance::KinematicsStatus::kOk) != finite) {
          finding(std::string("update(): status ") + (finite ? "not ok for finite q" : "ok for a NaN in q"));
        }
        if (status == clearance::KinematicsStatus::kOk) {
          scene.q = q;
          scene.base = base;
        }
        break;
      }
      default: {  // query
        const double range = in.bounded(0.5, false);
        scene.compare(range, 1 + in.u8() % 8);
        break;
      }
    }
  }
  scene.compare(0.1, 4);
  return 0;
}
