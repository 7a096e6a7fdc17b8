#pragma once
// The benchmarks' scanned room: an 8 m x 6 m x 3 m room (floor, ceiling,
// four walls) with five pieces of furniture, each an axis-aligned box whose
// faces a depth sensor sees; N points spread over the faces by area with
// 5 mm of noise along each face normal. World frame, metres; the floor is
// z = 0 and the room is centred on the z axis, so a robot at the origin
// stands in its free space.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace clearance::bench {

inline const Eigen::Vector3d kRoomHalf(4.0, 3.0, 1.5);
inline const Eigen::Vector3d kRoomCentre(0.0, 0.0, 1.5);

/// An axis-aligned box whose faces are scanned.
struct SurfaceBox {
  Eigen::Vector3d centre;
  Eigen::Vector3d half;
};

inline std::vector<SurfaceBox> room_surfaces() {
  return {
      {kRoomCentre, kRoomHalf},                                             // floor, ceiling, walls
      {{1.5, 1.0, 0.4}, {0.8, 0.4, 0.4}},                                   // table
      {{-2.5, -2.0, 0.9}, {0.4, 0.3, 0.9}},                                 // cupboard
      {{-1.0, 2.4, 0.5}, {1.0, 0.3, 0.5}},                                  // shelf
      {{2.8, -1.8, 0.25}, {0.25, 0.25, 0.25}},                              // crate
      {{0.0, -0.5, 0.05}, {0.5, 0.5, 0.05}},                                // pallet
  };
}

/// N points on the scene's box faces, by area, with 5 mm normal noise.
inline std::vector<Eigen::Vector3d> room_scan(std::size_t n, std::uint64_t seed = 20261217) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  struct Face {
    const SurfaceBox* box;
    int axis;
    double side;
    double area;
  };
  const std::vector<SurfaceBox> boxes = room_surfaces();
  std::vector<Face> faces;
  double total = 0.0;
  for (const SurfaceBox& b : boxes) {
    for (int axis = 0; axis < 3; ++axis) {
      const double area = 4.0 * b.half[(axis + 1) % 3] * b.half[(axis + 2) % 3];
      for (double side : {-1.0, 1.0}) {
        faces.push_back({&b, axis, side, area});
        total += area;
      }
    }
  }
  std::discrete_distribution<std::size_t> pick(faces.size(), 0.0, static_cast<double>(faces.size()),
                                               [&](double x) { return faces[static_cast<std::size_t>(x)].area; });
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) {
    const Face& f = faces[pick(rng)];
    Eigen::Vector3d local(u(rng), u(rng), u(rng));
    local = local.cwiseProduct(f.box->half);
    local[f.axis] = f.side * f.box->half[f.axis] + noise(rng);
    p = f.box->centre + local;
  }
  return points;
}

}  // namespace clearance::bench
