// URDF (and optional SRDF) loading, then the monitor on what loaded.
//
// Input: URDF text, optionally followed by kSrdfSeparator and SRDF text. The
// URDF is written to <scratch>/robot.urdf, next to links to the meshes of
// tests/data/fuzz-findings and fuzz/data (small valid meshes; meshes/wheel.stl
// is the tetrahedron too), so relative mesh filenames in the reproducers and
// seeds resolve. Any std::exception is a clean
// rejection. A model that loads must be usable: the monitor is built on it,
// updated at the home configuration and at a second one, and queried; a NaN
// distance or a found pair with a non-finite distance is a finding.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "clearance/monitor/monitor.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "fuzz_support.h"

namespace {

namespace fs = std::filesystem;
using clearance::fuzz::finding;

constexpr const char* kSrdfSeparator = "\n%%SRDF%%\n";

// Links, in the scratch folder, to every mesh file a seed or reproducer
// names by a relative path.
void link_meshes() {
  static const bool done = [] {
    const fs::path project = CLEARANCE_PROJECT_DIR;
    const fs::path& scratch = clearance::fuzz::scratch_dir();
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(project / "tests/data/fuzz-findings", ec)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".urdf" || ext == ".yaml" || ext == ".md" || ext == ".py" || ext == ".sh") continue;
      fs::create_symlink(entry.path(), scratch / entry.path().filename(), ec);
    }
    for (const auto& entry : fs::directory_iterator(project / "fuzz/data", ec)) {
      fs::create_symlink(entry.path(), scratch / entry.path().filename(), ec);
    }
    fs::create_directories(scratch / "meshes", ec);
    // mobile_manipulator.urdf's wheels: the small tetrahedron instead of the
    // 113 KiB wheel, whose fit takes ~10 s per input under the fuzz build's
    // instrumentation (0.1 s in a release build); the mesh harness fits
    // meshes on their own.
    fs::create_symlink(project / "fuzz/data/tetra.stl", scratch / "meshes/wheel.stl", ec);
    return true;
  }();
  (void)done;
}

void check_pair(const clearance::MonitorPair& pair, const char* what) {
  if (std::isnan(pair.distance()) || (pair.found() && !std::isfinite(pair.distance()))) {
    finding(std::string("monitor ") + what + " gave distance " + std::to_string(pair.distance()));
  }
}

void exercise(clearance::RobotModel model) {
  clearance::Monitor monitor(std::move(model));
  monitor.add_obstacle(clearance::Sphere(Eigen::Vector3d(0.5, 0.2, 0.8), 0.1));
  monitor.add_obstacle(clearance::Halfspace(Eigen::Vector3d::UnitZ(), -0.01));
  const clearance::RobotModel& m = monitor.model();
  Eigen::VectorXd q = m.home_configuration();
  std::vector<clearance::MonitorPair> per_link;
  std::vector<clearance::MonitorPair> near;
  near.reserve(16);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {  // every movable joint halfway to its upper limit
      for (int i = 0; i < m.num_positions(); ++i) {
        const clearance::JointLimits& lim = m.joints()[static_cast<std::size_t>(m.joint_of_position(i))].limits;
        if (std::isfinite(lim.upper) && std::isfinite(lim.lower)) q[i] = 0.5 * (q[i] + lim.upper);
      }
    }
    if (monitor.update(q, clearance::BasePose{0.1, -0.2, 0.3}) != clearance::KinematicsStatus::kOk) continue;
    check_pair(monitor.closest(), "closest()");
    for (const clearance::MonitorPair& p : monitor.closest_by_class()) check_pair(p, "closest_by_class()");
    monitor.closest_per_link(per_link);
    for (const clearance::MonitorPair& p : per_link) check_pair(p, "closest_per_link()");
    monitor.pairs_within(0.05, near, clearance::Monitor::OutCapacity::kFixed);
    for (const clearance::MonitorPair& p : near) check_pair(p, "pairs_within()");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  link_meshes();
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t separator = input.find(kSrdfSeparator);
  const std::string urdf_path = clearance::fuzz::write_scratch("robot.urdf", input.substr(0, separator));
  try {
    clearance::RobotModel model = clearance::load_urdf(urdf_path);
    if (separator != std::string::npos) {
      const std::string srdf_path = clearance::fuzz::write_scratch(
          "robot.srdf", input.substr(separator + std::char_traits<char>::length(kSrdfSeparator)));
      model = clearance::apply_srdf(model, srdf_path);
    }
    exercise(std::move(model));
  } catch (const std::exception& e) {
    clearance::fuzz::rejected(e);
  }
  return 0;
}
