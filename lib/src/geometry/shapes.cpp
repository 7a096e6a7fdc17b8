#include "clearance/geometry/shapes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace clearance {
namespace {

// A rotation is accepted when R^T R = I and det R = 1 to this tolerance:
// loose enough for rotations composed in double, tight enough to catch a
// scaled or sheared matrix.
constexpr double kRotationTolerance = 1e-9;

[[noreturn]] void fail(const char* shape, const char* field, const std::string& why) {
  std::ostringstream message;
  message << shape << "." << field << ": " << why;
  throw std::invalid_argument(message.str());
}

void require_finite(const char* shape, const char* field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) {
    std::ostringstream why;
    why << "must be finite (got " << v.transpose() << ")";
    fail(shape, field, why.str());
  }
}

void require_size(const char* shape, const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    fail(shape, field, "must be finite and >= 0 (got " + std::to_string(value) + ")");
  }
}

}  // namespace

Sphere::Sphere(const Eigen::Vector3d& centre, double radius_in) : p_WC(centre), radius(radius_in) { validate(*this); }

Capsule::Capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double radius_in)
    : p_WP(p), p_WQ(q), radius(radius_in) {
  validate(*this);
}

Box::Box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents_in)
    : X_WB(pose), half_extents(half_extents_in) {
  validate(*this);
}

Halfspace::Halfspace(const Eigen::Vector3d& normal, double offset_in) : n_W(normal), offset(offset_in) {
  require_finite("Halfspace", "normal", normal);
  const double norm = normal.norm();
  if (!(norm > 0.0)) fail("Halfspace", "normal", "must be non-zero");
  if (!std::isfinite(offset)) fail("Halfspace", "offset", "must be finite");
  n_W = normal / norm;
}

void validate(const Sphere& sphere) {
  require_finite("Sphere", "centre", sphere.p_WC);
  require_size("Sphere", "radius", sphere.radius);
}

void validate(const Capsule& capsule) {
  require_finite("Capsule", "p", capsule.p_WP);
  require_finite("Capsule", "q", capsule.p_WQ);
  require_size("Capsule", "radius", capsule.radius);
}

void validate(const Box& box) {
  if (!box.X_WB.matrix().allFinite()) fail("Box", "pose", "must be finite");
  const Eigen::Matrix3d R = box.X_WB.linear();
  const double orthogonality_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality_error > kRotationTolerance || std::abs(R.determinant() - 1.0) > kRotationTolerance) {
    fail("Box", "pose", "rotation must be orthonormal with determinant +1");
  }
  if (box.X_WB.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    fail("Box", "pose", "last row must be (0, 0, 0, 1)");
  }
  for (int i = 0; i < 3; ++i) {
    const char* fields[3] = {"half_extents.x", "half_extents.y", "half_extents.z"};
    require_size("Box", fields[i], box.half_extents[i]);
  }
}

void validate(const Halfspace& halfspace) {
  require_finite("Halfspace", "normal", halfspace.n_W);
  if (std::abs(halfspace.n_W.norm() - 1.0) > kRotationTolerance) fail("Halfspace", "normal", "must be unit length");
  if (!std::isfinite(halfspace.offset)) fail("Halfspace", "offset", "must be finite");
}

void validate(const Shape& shape) {
  std::visit([](const auto& s) { validate(s); }, shape);
}

const char* shape_name(const Shape& shape) noexcept {
  constexpr const char* names[] = {"sphere", "capsule", "box", "halfspace"};
  return names[shape.index()];
}

Shape transformed(const Eigen::Isometry3d& X_AB, const Shape& shape_B) noexcept {
  return std::visit(
      [&X_AB](const auto& s) -> Shape {
        using T = std::decay_t<decltype(s)>;
        T moved = s;
        if constexpr (std::is_same_v<T, Sphere>) {
          moved.p_WC = X_AB * s.p_WC;
        } else if constexpr (std::is_same_v<T, Capsule>) {
          moved.p_WP = X_AB * s.p_WP;
          moved.p_WQ = X_AB * s.p_WQ;
        } else if constexpr (std::is_same_v<T, Box>) {
          moved.X_WB = X_AB * s.X_WB;
        } else {
          // {x_B : n_B . x_B <= c} maps to {x_A : (R n_B) . x_A <= c + (R n_B) . t}.
          moved.n_W = X_AB.linear() * s.n_W;
          moved.offset = s.offset + moved.n_W.dot(X_AB.translation());
        }
        return moved;
      },
      shape_B);
}

}  // namespace clearance
