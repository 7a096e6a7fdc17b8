#include "clearance/motion/angles.h"

#include <cmath>

namespace clearance {

double wrap_angle(double angle) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  // remainder() is exact and lands in [-pi, pi]; -pi is mapped to +pi.
  const double wrapped = std::remainder(angle, 2.0 * kPi);
  return wrapped <= -kPi ? wrapped + 2.0 * kPi : wrapped;
}

}  // namespace clearance
