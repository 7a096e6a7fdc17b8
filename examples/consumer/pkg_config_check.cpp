// Compiled and linked with nothing but `pkg-config --cflags --libs clearance`
// (scripts/consumer.sh): touches every installed library, so a missing
// library or dependency in clearance.pc fails to link.
//
//   pkg_config_check ROBOTS_DIR   (the installed share/clearance/robots)

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "clearance/adapters/ccd_adapter.h"
#include "clearance/adapters/fcl_adapter.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/monitor/monitor.h"
#include "clearance/robot/urdf_loader.h"
#include "clearance/simulation/scenario.h"
#include "clearance/version.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pkg_config_check ROBOTS_DIR\n");
    return 2;
  }
  try {
    const std::string robots = argv[1];
    // Two unit balls with centres 3 m apart are 1 m apart (hand algebra).
    const clearance::Sphere a(Eigen::Vector3d(0.0, 0.0, 0.0), 1.0);
    const clearance::Sphere b(Eigen::Vector3d(3.0, 0.0, 0.0), 1.0);
    const double ours = clearance::signed_distance(a, b).distance;
    clearance::fcl_adapter::FclPair fcl_pair(a, b);
    const double fcl = fcl_pair.distance(clearance::fcl_adapter::Solver::kIndep, false).distance;
    const bool ccd_overlap = clearance::ccd_adapter::CcdPair(a, b).gjk_intersect();

    clearance::Monitor monitor(clearance::load_urdf(robots + "/mobile_manipulator.urdf"));
    const clearance::Scenario scenario = clearance::load_scenario(robots + "/scenarios/mobile_manipulator.yaml");

    std::printf(
        "clearance %s via pkg-config: sphere-sphere %.9f m (FCL %.9f m, libccd overlap %s), %d robot pairs, "
        "scenario %s\n",
        CLEARANCE_VERSION_STRING, ours, fcl, ccd_overlap ? "yes" : "no", monitor.num_robot_pairs(),
        scenario.name.c_str());
    return std::abs(ours - 1.0) < 1e-12 && std::abs(fcl - 1.0) < 1e-6 && !ccd_overlap ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pkg_config_check: %s\n", e.what());
    return 1;
  }
}
