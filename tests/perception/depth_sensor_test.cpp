// The simulated depth camera and planar lidar against hand-derived scenes: a
// wall at a known distance (range = distance / cos(angle to its normal) per
// beam), a sphere's silhouette (hit iff the beam's angle to the centre is
// below asin(r / L), at L cos θ − sqrt(r² − L² sin² θ)), a square room for
// the lidar, noise statistics with a fixed seed, the range limits, and bad
// input naming its field.
#include "clearance/perception/depth_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/perception/point_cloud.h"
#include "clearance/perception/ray_cast.h"
#include "support/allocation_counter.h"
#include "support/expect_throw_naming.h"
#include "support/random_motion.h"

namespace clearance {
namespace {

using testing::expect_throw_naming;
using testing::random_isometry;

constexpr double kPi = 3.14159265358979323846;

/// The plane z_C = distance in front of a camera at X_WC, as the solid
/// half-space beyond it (outward normal towards the camera).
Halfspace wall_ahead(const Eigen::Isometry3d& X_WC, double distance) {
  const Eigen::Vector3d n_W = -X_WC.linear().col(2);
  return Halfspace(n_W, n_W.dot(X_WC * Eigen::Vector3d(0, 0, distance)));
}

/// Pixel (u, v)'s beam in C, from the header's pinhole model written out.
Eigen::Vector3d pixel_direction(int u, int v, int width, int height, double hfov) {
  const double f = 0.5 * width / std::tan(0.5 * hfov);
  return Eigen::Vector3d((u + 0.5 - 0.5 * width) / f, (v + 0.5 - 0.5 * height) / f, 1.0).normalized();
}

DepthCameraSpec camera_spec(int width, int height, double hfov, double max_range = 10.0) {
  DepthCameraSpec spec;
  spec.width = width;
  spec.height = height;
  spec.horizontal_fov = hfov;
  spec.range.max_range = max_range;
  return spec;
}

TEST(DepthCamera, PinholeConvention) {
  const DepthCamera camera(camera_spec(64, 48, 1.2), Eigen::Isometry3d::Identity());
  // The outer edge of the first and last columns lies at +-hfov/2.
  const double f = camera.focal_length();
  EXPECT_NEAR(std::atan(32.0 / f), 0.6, 1e-15);
  EXPECT_NEAR(camera.vertical_fov(), 2.0 * std::atan(std::tan(0.6) * 48.0 / 64.0), 1e-15);
  // z forward, x right (increasing u), y down (increasing v).
  EXPECT_LT(camera.ray_direction_C(0, 24).x(), 0.0);
  EXPECT_GT(camera.ray_direction_C(63, 24).x(), 0.0);
  EXPECT_LT(camera.ray_direction_C(32, 0).y(), 0.0);
  EXPECT_GT(camera.ray_direction_C(32, 47).y(), 0.0);
  EXPECT_GT(camera.ray_direction_C(32, 24).z(), 0.99);
  EXPECT_NEAR(camera.ray_direction_C(5, 7).norm(), 1.0, 1e-15);
  EXPECT_EQ(camera.ray_count(), 64u * 48u);
}

TEST(DepthCamera, WallAtKnownDistanceGivesDistanceOverCosine) {
  std::mt19937_64 rng(7);
  const int width = 40;
  const int height = 30;
  const double hfov = 1.5;
  for (int pose = 0; pose < 5; ++pose) {
    const Eigen::Isometry3d X_WC = pose == 0 ? Eigen::Isometry3d::Identity() : random_isometry(rng, 2.0);
    const double D = 1.0 + pose;
    DepthCamera camera(camera_spec(width, height, hfov), X_WC);
    const std::vector<Shape> scene = {wall_ahead(X_WC, D)};
    std::vector<Eigen::Vector3d> points;
    std::vector<double> ranges;
    EXPECT_EQ(camera.scan(scene, &points, &ranges), camera.ray_count());
    ASSERT_EQ(points.size(), camera.ray_count());
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * width + u;
        const Eigen::Vector3d d_C = pixel_direction(u, v, width, height, hfov);
        const double cos_angle = d_C.z();
        ASSERT_NEAR(ranges[i], D / cos_angle, 1e-12) << "pixel " << u << ", " << v;
        // In the camera frame the point lies on the plane z = D.
        const Eigen::Vector3d p_C = X_WC.inverse() * points[i];
        EXPECT_NEAR(p_C.z(), D, 1e-12);
        EXPECT_LE((p_C - ranges[i] * d_C).norm(), 1e-12);
      }
    }
  }
}

TEST(DepthCamera, SphereSilhouette) {
  const int width = 120;
  const int height = 90;
  const double hfov = 1.0;
  const double L = 4.0;
  const double r = 0.8;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(0.5, -1.0, 2.0);
  DepthCamera camera(camera_spec(width, height, hfov), X_WC);
  const std::vector<Shape> scene = {Sphere(X_WC * Eigen::Vector3d(0, 0, L), r)};
  std::vector<Eigen::Vector3d> points;
  std::vector<double> ranges;
  const std::size_t returns = camera.scan(scene, &points, &ranges);
  const double silhouette = std::asin(r / L);
  std::size_t inside = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      const double theta = std::acos(std::min(1.0, pixel_direction(u, v, width, height, hfov).z()));
      if (theta < silhouette - 1e-9) {
        ++inside;
        const double expected = L * std::cos(theta) - std::sqrt(r * r - L * L * std::sin(theta) * std::sin(theta));
        ASSERT_NEAR(ranges[i], expected, 1e-9) << "pixel " << u << ", " << v;
        EXPECT_NEAR((points[i] - std::get<Sphere>(scene[0]).p_WC).norm(), r, 1e-12);
      } else if (theta > silhouette + 1e-9) {
        EXPECT_TRUE(std::isnan(ranges[i])) << "pixel " << u << ", " << v;
        EXPECT_TRUE(points[i].array().isNaN().all());
      }
    }
  }
  EXPECT_EQ(returns, inside);
  EXPECT_GT(inside, 1000u);
}

TEST(DepthCamera, NoiseStatisticsWithAFixedSeed) {
  const int width = 200;
  const int height = 150;
  const double hfov = 1.2;
  const double D = 3.0;
  const double sigma = 0.01;
  DepthCameraSpec spec = camera_spec(width, height, hfov);
  spec.range.noise_sigma = sigma;
  spec.range.seed = 42;
  DepthCamera camera(spec, Eigen::Isometry3d::Identity());
  const std::vector<Shape> scene = {wall_ahead(Eigen::Isometry3d::Identity(), D)};
  std::vector<Eigen::Vector3d> points;
  std::vector<double> ranges;
  ASSERT_EQ(camera.scan(scene, &points, &ranges), camera.ray_count());
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * width + u;
      const Eigen::Vector3d d_C = pixel_direction(u, v, width, height, hfov);
      const double error = ranges[i] - D / d_C.z();
      sum += error;
      sum_squares += error * error;
      // The noise is along the beam.
      EXPECT_LE((points[i] - ranges[i] * d_C).norm(), 1e-12);
    }
  }
  const double n = static_cast<double>(camera.ray_count());
  const double mean = sum / n;
  const double sd = std::sqrt(sum_squares / n - mean * mean);
  // Standard errors: sigma / sqrt(n) = 5.8e-5 m for the mean, sigma /
  // sqrt(2 n) = 0.41% for the deviation; bounds at five of them.
  EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(n));
  EXPECT_LT(std::abs(sd / sigma - 1.0), 5.0 / std::sqrt(2.0 * n));

  // The same seed gives the same scan, another seed another one.
  std::vector<double> again;
  camera.reseed(42);
  camera.scan(scene, &points, &again);
  EXPECT_EQ(again, ranges);
  DepthCamera other(spec, Eigen::Isometry3d::Identity());
  other.scan(scene, &points, &again);
  EXPECT_EQ(again, ranges);
  other.reseed(43);
  other.scan(scene, &points, &again);
  EXPECT_NE(again, ranges);
}

TEST(DepthCamera, RangeLimits) {
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  // A wall at 5 m beyond a 4 m max range: nothing returns.
  DepthCamera short_camera(camera_spec(8, 6, 0.5, 4.0), X_WC);
  std::vector<Eigen::Vector3d> points;
  EXPECT_EQ(short_camera.scan({wall_ahead(X_WC, 5.0)}, &points), 0u);
  for (const Eigen::Vector3d& p : points) EXPECT_TRUE(p.array().isNaN().all());

  // A head sphere of radius 0.1 around the camera: invisible from a min
  // range of 0.15 m (the wall is seen), blinding from 0.05 m (the beams
  // start inside it).
  const std::vector<Shape> scene = {Sphere({0, 0, 0}, 0.1), wall_ahead(X_WC, 2.0)};
  DepthCameraSpec spec = camera_spec(8, 6, 0.5);
  spec.range.min_range = 0.15;
  DepthCamera camera(spec, X_WC);
  std::vector<double> ranges;
  EXPECT_EQ(camera.scan(scene, &points, &ranges), camera.ray_count());
  for (std::size_t i = 0; i < ranges.size(); ++i) EXPECT_GT(ranges[i], 2.0 - 1e-12);
  spec.range.min_range = 0.05;
  DepthCamera blinded(spec, X_WC);
  EXPECT_EQ(blinded.scan(scene, &points, &ranges), 0u);

  // Noise that pushes a return past max_range drops it: a wall whose ranges
  // reach up to just below max_range (2.985 m at the centre, 3 m at the
  // edges) loses a part of its returns, and none left is beyond the limit.
  spec = camera_spec(100, 100, 0.2, 3.0);
  spec.range.noise_sigma = 0.01;
  DepthCamera noisy(spec, X_WC);
  const std::size_t returns = noisy.scan({wall_ahead(X_WC, 3.0 * std::cos(0.1) - 1e-6)}, &points, &ranges);
  EXPECT_GT(returns, 1000u);
  EXPECT_LT(returns, 9500u);
  for (double r : ranges) {
    if (!std::isnan(r)) {
      EXPECT_LE(r, 3.0);
    }
  }
}

TEST(DepthCamera, EveryBeamIsTheFirstHitAmongAllShapes) {
  // Random shapes around, behind, beside and straddling the camera, and
  // beyond its range: each beam's return is ray_cast_first's over the whole
  // list from min_range on (the camera casts a shape only over the pixels
  // its bounding ball may cover).
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> place(-4.0, 4.0);
  std::uniform_real_distribution<double> size(0.02, 1.0);
  for (int scene_index = 0; scene_index < 4; ++scene_index) {
    const Eigen::Isometry3d X_WC = random_isometry(rng, 1.0);
    std::vector<Shape> scene;
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d c = X_WC.translation() + Eigen::Vector3d(place(rng), place(rng), place(rng));
      const Eigen::Isometry3d X = random_isometry(rng, 0.0);
      if (k % 3 == 0) scene.emplace_back(Sphere(c, size(rng)));
      if (k % 3 == 1) scene.emplace_back(Capsule(c, c + size(rng) * X.linear().col(0), 0.3 * size(rng)));
      if (k % 3 == 2) {
        Eigen::Isometry3d pose = X;
        pose.translation() = c;
        scene.emplace_back(Box(pose, {size(rng), size(rng), size(rng)}));
      }
    }
    scene.emplace_back(Halfspace(X_WC.linear() * Eigen::Vector3d(0.3, -1.0, 0.2), -6.0 + X_WC.translation().y()));
    DepthCameraSpec spec = camera_spec(64, 48, 2.0, 5.0);
    spec.range.min_range = 0.05;
    DepthCamera camera(spec, X_WC);
    std::vector<Eigen::Vector3d> points;
    std::vector<double> ranges;
    const std::size_t returns = camera.scan(scene, &points, &ranges);
    std::size_t expected_returns = 0;
    for (int v = 0; v < spec.height; ++v) {
      for (int u = 0; u < spec.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * spec.width + u;
        const Eigen::Vector3d d_W = X_WC.linear() * camera.ray_direction_C(u, v);
        const RayHit h = ray_cast_first(scene, {X_WC.translation() + 0.05 * d_W, d_W}, 5.0 - 0.05);
        if (h.hit && h.distance > 0.0) {
          ++expected_returns;
          ASSERT_EQ(ranges[i], 0.05 + h.distance) << "scene " << scene_index << " pixel " << u << ", " << v;
          ASSERT_EQ(points[i], h.p_WH);
        } else {
          ASSERT_TRUE(std::isnan(ranges[i])) << "scene " << scene_index << " pixel " << u << ", " << v;
        }
      }
    }
    EXPECT_EQ(returns, expected_returns);
    EXPECT_GT(returns, 100u);
    EXPECT_LT(returns, camera.ray_count());
  }
}

TEST(DepthCamera, CloudDropsTheMisses) {
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  DepthCamera camera(camera_spec(60, 40, 1.0), X_WC);
  std::vector<Eigen::Vector3d> points;
  const std::size_t returns = camera.scan({Sphere({0, 0, 3}, 0.5)}, &points);
  ASSERT_GT(returns, 0u);
  ASSERT_LT(returns, camera.ray_count());
  PointCloud cloud;
  cloud.build(points, 0.0);
  EXPECT_EQ(cloud.size(), returns);
  EXPECT_EQ(cloud.dropped_points(), camera.ray_count() - returns);
}

TEST(DepthSensors, ScanIntoSizedBuffersAllocatesNothing) {
  DepthCameraSpec spec = camera_spec(32, 24, 1.0);
  spec.range.noise_sigma = 0.005;
  DepthCamera camera(spec, Eigen::Isometry3d::Identity());
  const std::vector<Shape> scene = {wall_ahead(Eigen::Isometry3d::Identity(), 2.0), Sphere({0, 0, 1}, 0.2),
                                    Capsule({-1, 0, 1.5}, {1, 0, 1.5}, 0.1),
                                    Box(Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.0, 1.0)), {0.1, 0.1, 0.1})};
  std::vector<Eigen::Vector3d> points(camera.ray_count());
  std::vector<double> ranges(camera.ray_count());
  PlanarLidarSpec planar;
  planar.beam_count = 360;
  planar.angle_min = -kPi;
  planar.angle_max = kPi;
  planar.range.noise_sigma = 0.01;
  PlanarLidar lidar(planar, Eigen::Isometry3d(Eigen::Translation3d(0.0, -0.5, 1.0)));  // sees the sphere
  std::vector<Eigen::Vector3d> beams(lidar.ray_count());
  testing::g_allocations = 0;
  testing::g_counting = true;
  std::size_t returns = camera.scan(scene.data(), scene.size(), points.data(), ranges.data());
  returns += camera.scan(scene, &points, &ranges);
  const std::size_t lidar_returns = lidar.scan(scene, &beams);
  testing::g_counting = false;
  EXPECT_EQ(testing::g_allocations.load(), 0);
  EXPECT_GT(returns, 0u);
  EXPECT_GT(lidar_returns, 0u);
}

TEST(DepthCamera, BadInputNamesTheField) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const auto make = [&](DepthCameraSpec spec) { return [spec, I] { DepthCamera camera(spec, I); }; };
  DepthCameraSpec s = camera_spec(0, 10, 1.0);
  expect_throw_naming<std::invalid_argument>(make(s), {"DepthCamera", "width"});
  s = camera_spec(10, -3, 1.0);
  expect_throw_naming<std::invalid_argument>(make(s), {"height"});
  s = camera_spec(100000, 100000, 1.0);
  expect_throw_naming<std::invalid_argument>(make(s), {"width", "height"});
  for (double fov : {0.0, -0.5, kPi, 4.0, std::numeric_limits<double>::quiet_NaN()}) {
    s = camera_spec(10, 10, fov);
    expect_throw_naming<std::invalid_argument>(make(s), {"horizontal_fov"});
  }
  s = camera_spec(10, 10, 1.0);
  s.range.min_range = -0.1;
  expect_throw_naming<std::invalid_argument>(make(s), {"min_range"});
  for (double max_range : {-1.0, 0.0, std::numeric_limits<double>::infinity(), 2e5}) {
    s = camera_spec(10, 10, 1.0, max_range);
    expect_throw_naming<std::invalid_argument>(make(s), {"max_range"});
  }
  s = camera_spec(10, 10, 1.0);
  s.range.noise_sigma = -0.01;
  expect_throw_naming<std::invalid_argument>(make(s), {"noise_sigma"});

  // Poses: scaled, sheared, a broken last row, NaN, too far.
  DepthCamera camera(camera_spec(10, 10, 1.0), I);
  Eigen::Isometry3d X = I;
  X.linear() *= 1.01;
  expect_throw_naming<std::invalid_argument>([&] { camera.set_pose(X); }, {"X_WC", "rigid"});
  X = I;
  X.linear()(0, 1) = 1e-6;
  expect_throw_naming<std::invalid_argument>([&] { camera.set_pose(X); }, {"X_WC"});
  X = I;
  X.matrix()(3, 0) = 1.0;
  expect_throw_naming<std::invalid_argument>([&] { camera.set_pose(X); }, {"X_WC", "last row"});
  X = I;
  X.translation().x() = std::numeric_limits<double>::quiet_NaN();
  expect_throw_naming<std::invalid_argument>([&] { camera.set_pose(X); }, {"X_WC", "finite"});
  X = I;
  X.translation().x() = 1e6;
  expect_throw_naming<std::invalid_argument>([&] { camera.set_pose(X); }, {"X_WC"});
  Eigen::Isometry3d reflection = I;
  reflection.linear()(2, 2) = -1.0;
  expect_throw_naming<std::invalid_argument>([&] { DepthCamera c(camera_spec(10, 10, 1.0), reflection); }, {"X_WC"});
  // A refused pose leaves the old one.
  EXPECT_TRUE(camera.pose().isApprox(I));
}

// --- Planar lidar -------------------------------------------------------

PlanarLidarSpec lidar_spec(int beams, double angle_min, double angle_max, double max_range = 20.0) {
  PlanarLidarSpec spec;
  spec.beam_count = beams;
  spec.angle_min = angle_min;
  spec.angle_max = angle_max;
  spec.range.max_range = max_range;
  return spec;
}

TEST(PlanarLidar, SquareRoomGivesHalfWidthOverTheLargerCosine) {
  // Walls at x = +-a, y = +-a around the lidar at (1, 2, 0.3), yawed by 0.4
  // rad: beam angle θ in L is world angle θ + 0.4, range a / max(|cos|, |sin|).
  const double a = 3.0;
  const double yaw = 0.4;
  const Eigen::Vector3d centre(1.0, 2.0, 0.3);
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WL.translation() = centre;
  const std::vector<Shape> room = {Halfspace({-1, 0, 0}, -(centre.x() + a)), Halfspace({1, 0, 0}, centre.x() - a),
                                   Halfspace({0, -1, 0}, -(centre.y() + a)), Halfspace({0, 1, 0}, centre.y() - a)};
  PlanarLidar lidar(lidar_spec(721, -kPi, kPi), X_WL);
  EXPECT_DOUBLE_EQ(lidar.beam_angle(0), -kPi);
  EXPECT_DOUBLE_EQ(lidar.beam_angle(720), kPi);
  EXPECT_NEAR(lidar.beam_angle(360), 0.0, 1e-15);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> ranges;
  EXPECT_EQ(lidar.scan(room, &points, &ranges), 721u);
  for (int i = 0; i < 721; ++i) {
    const double theta = -kPi + i * (2.0 * kPi / 720.0) + yaw;
    const double expected = a / std::max(std::abs(std::cos(theta)), std::abs(std::sin(theta)));
    EXPECT_NEAR(ranges[i], expected, 1e-12) << "beam " << i;
    const Eigen::Vector3d p = points[i];
    EXPECT_NEAR(p.z(), centre.z(), 1e-12);
    EXPECT_NEAR((p - centre).head<2>().cwiseAbs().maxCoeff(), a, 1e-12);
    EXPECT_NEAR(std::atan2(p.y() - centre.y(), p.x() - centre.x()), std::remainder(theta, 2.0 * kPi), 1e-12);
  }
}

TEST(PlanarLidar, NoiseAndLimits) {
  // A cylinder-like ring of returns: a sphere of radius 5 around the lidar,
  // seen from inside (min range 0: the beams start inside it, so nothing
  // returns), and a wall beyond max range.
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  PlanarLidar single(lidar_spec(1, 0.5, 0.5), I);
  EXPECT_DOUBLE_EQ(single.beam_angle(0), 0.5);
  std::vector<Eigen::Vector3d> points;
  EXPECT_EQ(single.scan({Sphere({0, 0, 0}, 5.0)}, &points), 0u);
  PlanarLidar short_lidar(lidar_spec(90, 0.0, kPi / 2, 2.0), I);
  EXPECT_EQ(short_lidar.scan({Halfspace({-1, 0, 0}, -3.0)}, &points), 0u);

  // Noise along the beam, with the documented statistics.
  PlanarLidarSpec spec = lidar_spec(20000, -1.0, 1.0);
  spec.range.noise_sigma = 0.02;
  spec.range.seed = 9;
  PlanarLidar lidar(spec, I);
  std::vector<double> ranges;
  ASSERT_EQ(lidar.scan({Halfspace({-1, 0, 0}, -4.0)}, &points, &ranges), 20000u);
  double sum = 0.0;
  double sum_squares = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double error = ranges[i] - 4.0 / std::cos(lidar.beam_angle(i));
    sum += error;
    sum_squares += error * error;
  }
  const double n = 20000.0;
  const double mean = sum / n;
  const double sd = std::sqrt(sum_squares / n - mean * mean);
  EXPECT_LT(std::abs(mean), 5.0 * 0.02 / std::sqrt(n));
  EXPECT_LT(std::abs(sd / 0.02 - 1.0), 5.0 / std::sqrt(2.0 * n));
}

TEST(PlanarLidar, BadInputNamesTheField) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const auto make = [&](PlanarLidarSpec spec) { return [spec, I] { PlanarLidar lidar(spec, I); }; };
  expect_throw_naming<std::invalid_argument>(make(lidar_spec(0, 0, 1)), {"PlanarLidar", "beam_count"});
  expect_throw_naming<std::invalid_argument>(make(lidar_spec(10, 1, 0)), {"angle_max"});
  expect_throw_naming<std::invalid_argument>(make(lidar_spec(10, 0, 7)), {"angle_max"});
  expect_throw_naming<std::invalid_argument>(make(lidar_spec(10, 1, 1)), {"angle_max"});
  expect_throw_naming<std::invalid_argument>(make(lidar_spec(10, std::nan(""), 1)), {"angle_min"});
  PlanarLidarSpec s = lidar_spec(10, 0, 1);
  s.range.noise_sigma = std::numeric_limits<double>::infinity();
  expect_throw_naming<std::invalid_argument>(make(s), {"noise_sigma"});
  PlanarLidar lidar(lidar_spec(10, 0, 1), I);
  Eigen::Isometry3d X = I;
  X.linear() *= 0.5;
  expect_throw_naming<std::invalid_argument>([&] { lidar.set_pose(X); }, {"X_WL"});
}

}  // namespace
}  // namespace clearance
