#pragma once
// A generated robot with thousands of checked pairs, for the monitor's
// benchmarks and tests: base_link (box) -> torso_link (prismatic lift, box
// column) -> left_ and right_ arms of `arm_links` revolute links each, axes
// alternating between x and y, mounted at the torso's top and tilted
// outwards by 0.6 rad. Each arm link is `link_length` long (m) with one
// capsule collision (cylinder of radius `radius` and length `core`, m) in its
// middle. Joint limits ±`joint_limit` rad.

#include <sstream>
#include <string>

namespace clearance::validation {

struct LargeRobotOptions {
  int arm_links = 49;
  double link_length = 0.05;
  double core = 0.02;
  double radius = 0.012;
  double joint_limit = 0.3;
};

inline std::string large_robot_urdf(const LargeRobotOptions& o = {}) {
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"large_dual_arm\">\n"
    << "  <link name=\"base_link\"><collision><origin xyz=\"0 0 0.15\"/><geometry><box size=\"0.6 0.6 "
       "0.3\"/></geometry></collision></link>\n"
    << "  <joint name=\"torso_joint\" type=\"prismatic\"><parent link=\"base_link\"/><child link=\"torso_link\"/>"
       "<origin xyz=\"0 0 0.3\"/><axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"0.3\" effort=\"100\" "
       "velocity=\"0.1\"/></joint>\n"
    << "  <link name=\"torso_link\"><collision><origin xyz=\"0 0 0.3\"/><geometry><box size=\"0.2 0.3 "
       "0.6\"/></geometry></collision></link>\n";
  for (const std::string side : {"left", "right"}) {
    const double sign = side == "left" ? 1.0 : -1.0;
    std::string parent = "torso_link";
    for (int k = 0; k < o.arm_links; ++k) {
      const std::string link = side + "_link_" + std::to_string(k);
      u << "  <joint name=\"" << side << "_joint_" << k << "\" type=\"revolute\"><parent link=\"" << parent
        << "\"/><child link=\"" << link << "\"/>";
      if (k == 0) {
        u << "<origin xyz=\"0 " << sign * 0.2 << " 0.65\" rpy=\"" << -sign * 0.6 << " 0 0\"/>";
      } else {
        u << "<origin xyz=\"0 0 " << o.link_length << "\"/>";
      }
      u << "<axis xyz=\"" << (k % 2 == 0 ? "1 0 0" : "0 1 0") << "\"/><limit lower=\"" << -o.joint_limit
        << "\" upper=\"" << o.joint_limit << "\" effort=\"10\" velocity=\"1\"/></joint>\n";
      u << "  <link name=\"" << link << "\"><collision><origin xyz=\"0 0 " << 0.5 * o.link_length
        << "\"/><geometry><cylinder radius=\"" << o.radius << "\" length=\"" << o.core
        << "\"/></geometry></collision></link>\n";
      parent = link;
    }
  }
  u << "</robot>\n";
  return u.str();
}

}  // namespace clearance::validation
