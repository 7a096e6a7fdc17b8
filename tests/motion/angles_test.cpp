// wrap_angle against hand values.

#include "clearance/motion/angles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(WrapAngle, HandValues) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(0.1 + 20 * kPi), 0.1, 1e-13);
  EXPECT_TRUE(std::isnan(wrap_angle(NAN)));
  EXPECT_TRUE(std::isnan(wrap_angle(INFINITY)));
}

}  // namespace
}  // namespace clearance
