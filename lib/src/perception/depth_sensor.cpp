#include "clearance/perception/depth_sensor.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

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

/// What one beam returns (see the header): the first hit from min_range on,
/// its range perturbed by the noise, or NaN.
struct BeamCaster {
  const Shape* shapes;
  std::size_t count;
  const RangeSpec& range;
  std::mt19937_64& rng;
  std::normal_distribution<double>& normal;

  bool operator()(const Eigen::Vector3d& p_WS, const Eigen::Vector3d& d_W, Eigen::Vector3d* p_W,
                  double* measured) const noexcept {
    const Ray ray{p_WS + range.min_range * d_W, d_W};
    const RayHit h = ray_cast_first(shapes, count, ray, range.max_range - range.min_range);
    // A hit at 0: the beam starts inside a shape, too close to measure.
    if (h.hit && h.distance > 0.0) {
      if (range.noise_sigma == 0.0) {
        *p_W = h.p_WH;
        if (measured != nullptr) *measured = range.min_range + h.distance;
        return true;
      }
      const double r = range.min_range + h.distance + range.noise_sigma * normal(rng);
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
};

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

std::size_t DepthCamera::scan(const Shape* shapes, std::size_t count, Eigen::Vector3d* p_W, double* ranges) noexcept {
  const BeamCaster cast{shapes, count, spec_.range, rng_, normal_};
  const Eigen::Matrix3d& R_WC = X_WC_.linear();
  const Eigen::Vector3d p_WC = X_WC_.translation();
  std::size_t returns = 0;
  std::size_t i = 0;
  for (int v = 0; v < spec_.height; ++v) {
    for (int u = 0; u < spec_.width; ++u, ++i) {
      const Eigen::Vector3d d_W = R_WC * ray_direction_C(u, v);
      if (cast(p_WC, d_W, p_W + i, ranges == nullptr ? nullptr : ranges + i)) ++returns;
    }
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
  const BeamCaster cast{shapes, count, spec_.range, rng_, normal_};
  const Eigen::Matrix3d& R_WL = X_WL_.linear();
  const Eigen::Vector3d p_WL = X_WL_.translation();
  std::size_t returns = 0;
  for (int i = 0; i < spec_.beam_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (cast(p_WL, R_WL * ray_direction_L(i), p_W + k, ranges == nullptr ? nullptr : ranges + k)) ++returns;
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
