#pragma once
// Bit-for-bit comparison of monitor answers, for checks that two monitors
// (or two calls) agree exactly rather than within a tolerance.

#include <Eigen/Core>
#include <cmath>

#include "clearance/monitor/monitor.h"

namespace clearance::testing {

inline bool same_body(const Body& x, const Body& y) {
  return x.kind == y.kind && x.link == y.link && x.element == y.element && x.obstacle == y.obstacle &&
         x.obstacle_set == y.obstacle_set && x.set_element == y.set_element;
}

/// The same pair and result, bit for bit (NaN fields of a missing pair alike).
inline bool same_answer(const MonitorPair& x, const MonitorPair& y) {
  const auto same = [](double u, double v) { return u == v || (std::isnan(u) && std::isnan(v)); };
  const auto same3 = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return same(u.x(), v.x()) && same(u.y(), v.y()) && same(u.z(), v.z());
  };
  return x.pair_class == y.pair_class && same_body(x.a, y.a) && same_body(x.b, y.b) &&
         same(x.result.distance, y.result.distance) && same3(x.result.p_WA, y.result.p_WA) &&
         same3(x.result.p_WB, y.result.p_WB) && same3(x.result.n_AB_W, y.result.n_AB_W);
}

}  // namespace clearance::testing
