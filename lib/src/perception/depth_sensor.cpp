#include "clearance/perception/depth_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "clearance/geometry/bounding_sphere.h"
#include "clearance/perception/ray_cast.h"

namespace clearance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const char* sensor, const char* field, const std::string& why) {
  throw std::invalid_argument(std::string(sensor) + ": " + field + " " + why);
}

template <class T>
std::string got(T value) {
  std::ostringstream s;
  s << " (got " << value << ")";
  return s.str();
}

void require_pose(const char* sensor, const char* field, const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d& M = X.matrix();
  if (!M.allFinite()) fail(sensor, field, "must be finite");
  if (M.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) fail(sensor, field, "must have last row (0, 0, 0, 1)");
  const Eigen::Matrix3d R = X.linear();
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double determinant = std::abs(R.determinant() - 1.0);
  if (!(orthogonality <= kRigidityTolerance && determinant <= kRigidityTolerance)) {
    std::ostringstream why;
    why << "must be rigid: rotation orthonormal with determinant +1 to " << kRigidityTolerance << " (max |R^T R - I| "
        << orthogonality << ", |det R - 1| " << determinant << ")";
    fail(sensor, field, why.str());
  }
  if (!(X.translation().cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
    fail(sensor, field, "translation must be within +-1e5 m (kMaxCoordinate)");
  }
}

void require_range(const char* sensor, const RangeSpec& r) {
  if (!(r.min_range >= 0.0)) fail(sensor, "min_range", "must be finite and >= 0 m" + got(r.min_range));
  if (!(r.max_range > r.min_range && r.max_range <= kMaxCoordinate)) {
    fail(sensor, "max_range", "must be finite, above min_range and at most 1e5 m (kMaxCoordinate)" + got(r.max_range));
  }
  if (!(r.noise_sigma >= 0.0 && r.noise_sigma <= kMaxShapeSize)) {
    fail(sensor, "noise_sigma", "must be finite and in [0, 1e4] m" + got(r.noise_sigma));
  }
}

/// What a beam whose nearest hit from min_range on lies `distance` (m) along
/// it (+inf: none) returns (see the header): writes the point and the range,
/// or NaNs; *p_W holds the exact hit point on entry when distance is finite.
bool finish_beam(const RangeSpec& range, double distance, const Eigen::Vector3d& p_WS, const Eigen::Vector3d& d_W,
                 std::mt19937_64& rng, std::normal_distribution<double>& normal, Eigen::Vector3d* p_W,
                 double* measured) noexcept {
  // A hit at 0: the beam starts inside a shape, too close to measure.
  if (distance > 0.0 && distance <= range.max_range - range.min_range) {
    if (range.noise_sigma == 0.0) {
      if (measured != nullptr) *measured = range.min_range + distance;
      return true;
    }
    const double r = range.min_range + distance + range.noise_sigma * normal(rng);
    if (r >= range.min_range && r <= range.max_range) {
      *p_W = p_WS + r * d_W;
      if (measured != nullptr) *measured = r;
      return true;
    }
  }
  *p_W = Eigen::Vector3d::Constant(kNaN);
  if (measured != nullptr) *measured = kNaN;
  return false;
}

template <class Vector>
void fit(Vector* v, std::size_t n) {
  if (v != nullptr && v->size() != n) v->resize(n);
}

}  // namespace

DepthCamera::DepthCamera(const DepthCameraSpec& spec, const Eigen::Isometry3d& X_WC)
    : spec_(spec), X_WC_(Eigen::Isometry3d::Identity()), rng_(spec.range.seed) {
  const char* kName = "DepthCamera";
  if (spec.width < 1) fail(kName, "width", "must be a positive pixel count" + got(spec.width));
  if (spec.height < 1) fail(kName, "height", "must be a positive pixel count" + got(spec.height));
  if (static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) > kMaxSensorRays) {
    fail(kName, "width", "times height must be at most 5e7 pixels (kMaxSensorRays)");
  }
  if (!(spec.horizontal_fov > 0.0 && spec.horizontal_fov < kPi)) {
    fail(kName, "horizontal_fov", "must be in (0, pi) rad" + got(spec.horizontal_fov));
  }
  require_range(kName, spec.range);
  require_pose(kName, "X_WC", X_WC);
  X_WC_ = X_WC;
  focal_ = 0.5 * spec.width / std::tan(0.5 * spec.horizontal_fov);
  d_W_.resize(ray_count());
  nearest_.resize(ray_count());
}

void DepthCamera::set_pose(const Eigen::Isometry3d& X_WC) {
  require_pose("DepthCamera", "X_WC", X_WC);
  X_WC_ = X_WC;
}

double DepthCamera::vertical_fov() const noexcept { return 2.0 * std::atan(0.5 * spec_.height / focal_); }

Eigen::Vector3d DepthCamera::ray_direction_C(int u, int v) const noexcept {
  const Eigen::Vector3d d((u + 0.5 - 0.5 * spec_.width) / focal_, (v + 0.5 - 0.5 * spec_.height) / focal_, 1.0);
  return d.normalized();
}

bool DepthCamera::pixel_window(const Shape& shape, Window* window) const noexcept {
  *window = {0, spec_.width - 1, 0, spec_.height - 1};
  const BoundingSphere ball = bounding_sphere_of(shape);
  if (!std::isfinite(ball.radius)) return true;  // a half-space: every pixel
  const Eigen::Vector3d c_C = X_WC_.inverse() * ball.centre;
  const double r = ball.radius;
  // Beyond the range, or wholly behind the image plane z_C = 0 (every beam
  // has z_C > 0): no beam meets it.
  if (c_C.norm() - r > spec_.range.max_range || c_C.z() + r < 0.0) return false;
  // Reaching the plane z_C = 0: every pixel (a conservative answer).
  if (!(c_C.z() > 1.01 * r)) return true;
  // The ball's shadow on the x–z plane is the disc of radius r at (c_x,
  // c_z): a beam (x, y, 1) meets the ball only if (x, 1) meets the disc,
  // i.e. atan(x) is within asin(r / |(c_x, c_z)|) of atan2(c_x, c_z); the
  // same for y. The window adds a pixel of margin on each side for rounding.
  const auto range = [&](double c_lateral, int pixels, int* lo, int* hi) {
    const double centre_angle = std::atan2(c_lateral, c_C.z());
    const double half_angle = std::asin(std::min(1.0, r / std::hypot(c_lateral, c_C.z())));
    const double offset = 0.5 * pixels - 0.5;
    const double first = focal_ * std::tan(centre_angle - half_angle) + offset - 1.0;
    const double last = focal_ * std::tan(centre_angle + half_angle) + offset + 1.0;
    if (last < 0.0 || first > pixels - 1) return false;
    *lo = std::max(0, static_cast<int>(std::floor(std::max(first, 0.0))));
    *hi = std::min(pixels - 1, static_cast<int>(std::ceil(std::min(last, pixels - 1.0))));
    return true;
  };
  return range(c_C.x(), spec_.width, &window->u_first, &window->u_last) &&
         range(c_C.y(), spec_.height, &window->v_first, &window->v_last);
}

std::size_t DepthCamera::scan(const Shape* shapes, std::size_t count, Eigen::Vector3d* p_W, double* ranges) noexcept {
  // Shape by shape over the pixels its bounding ball may cover, each beam
  // keeping its nearest hit (a later shape replaces it only when strictly
  // nearer: the lowest index wins ties, as in ray_cast_first), then the
  // returns in beam order with their noise.
  const Eigen::Matrix3d& R_WC = X_WC_.linear();
  const Eigen::Vector3d p_WC = X_WC_.translation();
  const RangeSpec& range = spec_.range;
  const double reach = range.max_range - range.min_range;
  const std::size_t n = ray_count();
  for (std::size_t i = 0, v = 0; v < static_cast<std::size_t>(spec_.height); ++v) {
    for (int u = 0; u < spec_.width; ++u, ++i) {
      d_W_[i] = R_WC * ray_direction_C(u, static_cast<int>(v));
      nearest_[i] = std::numeric_limits<double>::infinity();
    }
  }
  for (std::size_t k = 0; k < count; ++k) {
    Window w;
    if (!pixel_window(shapes[k], &w)) continue;
    for (int v = w.v_first; v <= w.v_last; ++v) {
      for (int u = w.u_first; u <= w.u_last; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(spec_.width) + u;
        const Ray ray{p_WC + range.min_range * d_W_[i], d_W_[i]};
        const RayHit h = ray_cast(shapes[k], ray, std::min(nearest_[i], reach));
        if (h.hit && h.distance < nearest_[i]) {
          nearest_[i] = h.distance;
          p_W[i] = h.p_WH;
        }
      }
    }
  }
  std::size_t returns = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double* measured = ranges == nullptr ? nullptr : ranges + i;
    if (finish_beam(range, nearest_[i], p_WC, d_W_[i], rng_, normal_, p_W + i, measured)) ++returns;
  }
  return returns;
}

std::size_t DepthCamera::scan(const std::vector<Shape>& shapes, std::vector<Eigen::Vector3d>* p_W,
                              std::vector<double>* ranges) {
  fit(p_W, ray_count());
  fit(ranges, ray_count());
  return scan(shapes.data(), shapes.size(), p_W->data(), ranges == nullptr ? nullptr : ranges->data());
}

void DepthCamera::reseed(std::uint64_t seed) noexcept {
  rng_.seed(seed);
  normal_.reset();
}

PlanarLidar::PlanarLidar(const PlanarLidarSpec& spec, const Eigen::Isometry3d& X_WL)
    : spec_(spec), X_WL_(Eigen::Isometry3d::Identity()), rng_(spec.range.seed) {
  const char* kName = "PlanarLidar";
  if (spec.beam_count < 1) fail(kName, "beam_count", "must be positive" + got(spec.beam_count));
  if (static_cast<std::size_t>(spec.beam_count) > kMaxSensorRays) {
    fail(kName, "beam_count", "must be at most 5e7 (kMaxSensorRays)" + got(spec.beam_count));
  }
  if (!std::isfinite(spec.angle_min)) fail(kName, "angle_min", "must be finite" + got(spec.angle_min));
  if (!std::isfinite(spec.angle_max)) fail(kName, "angle_max", "must be finite" + got(spec.angle_max));
  const double span = spec.angle_max - spec.angle_min;
  if (!(span >= 0.0 && span <= 2.0 * kPi)) {
    fail(kName, "angle_max", "must be in [angle_min, angle_min + 2 pi] rad" + got(spec.angle_max));
  }
  if (spec.beam_count > 1 && !(span > 0.0)) {
    fail(kName, "angle_max", "must exceed angle_min when beam_count > 1" + got(spec.angle_max));
  }
  require_range(kName, spec.range);
  require_pose(kName, "X_WL", X_WL);
  X_WL_ = X_WL;
}

void PlanarLidar::set_pose(const Eigen::Isometry3d& X_WL) {
  require_pose("PlanarLidar", "X_WL", X_WL);
  X_WL_ = X_WL;
}

double PlanarLidar::beam_angle(int i) const noexcept {
  if (spec_.beam_count == 1) return spec_.angle_min;
  return spec_.angle_min + i * (spec_.angle_max - spec_.angle_min) / (spec_.beam_count - 1);
}

Eigen::Vector3d PlanarLidar::ray_direction_L(int i) const noexcept {
  const double a = beam_angle(i);
  return {std::cos(a), std::sin(a), 0.0};
}

std::size_t PlanarLidar::scan(const Shape* shapes, std::size_t count, Eigen::Vector3d* p_W, double* ranges) noexcept {
  const Eigen::Matrix3d& R_WL = X_WL_.linear();
  const Eigen::Vector3d p_WL = X_WL_.translation();
  const RangeSpec& range = spec_.range;
  std::size_t returns = 0;
  for (int i = 0; i < spec_.beam_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Eigen::Vector3d d_W = R_WL * ray_direction_L(i);
    const RayHit h =
        ray_cast_first(shapes, count, {p_WL + range.min_range * d_W, d_W}, range.max_range - range.min_range);
    const double distance = h.hit ? h.distance : std::numeric_limits<double>::infinity();
    if (h.hit) p_W[k] = h.p_WH;
    if (finish_beam(range, distance, p_WL, d_W, rng_, normal_, p_W + k, ranges == nullptr ? nullptr : ranges + k)) {
      ++returns;
    }
  }
  return returns;
}

std::size_t PlanarLidar::scan(const std::vector<Shape>& shapes, std::vector<Eigen::Vector3d>* p_W,
                              std::vector<double>* ranges) {
  fit(p_W, ray_count());
  fit(ranges, ray_count());
  return scan(shapes.data(), shapes.size(), p_W->data(), ranges == nullptr ? nullptr : ranges->data());
}

void PlanarLidar::reseed(std::uint64_t seed) noexcept {
  rng_.seed(seed);
  normal_.reset();
}

}  // namespace clearance
