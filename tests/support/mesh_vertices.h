#pragma once
// Mesh vertices read back independently of assimp, and how far a point lies
// outside a primitive: the truth that fitted primitives enclose their mesh.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "clearance/geometry/shapes.h"

namespace clearance::testing {

/// Every vertex of a binary STL, as written (repeated per triangle): 80-byte
/// header, uint32 triangle count, then per triangle a normal and three
/// vertices (float32 x 3 each) and a uint16. Fails the test on a short file.
inline std::vector<Eigen::Vector3d> read_binary_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  char header[80];
  in.read(header, 80);
  std::uint32_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 4);
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * count) << path << " is not a binary STL";
  std::vector<Eigen::Vector3d> vertices;
  for (std::uint32_t t = 0; t < count; ++t) {
    float f[12];
    in.read(reinterpret_cast<char*>(f), sizeof f);
    in.ignore(2);
    for (int v = 1; v < 4; ++v) vertices.emplace_back(f[3 * v], f[3 * v + 1], f[3 * v + 2]);
  }
  return vertices;
}

/// How far p lies outside the shape (m): > 0 outside, <= 0 inside. Spheres,
/// capsules and boxes only; any other shape fails the test.
inline double excess(const Shape& shape, const Eigen::Vector3d& p) {
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    const Eigen::Vector3d d = c->p_WQ - c->p_WP;
    const double t = d.squaredNorm() > 0.0 ? std::clamp((p - c->p_WP).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (c->p_WP + t * d)).norm() - c->radius;
  }
  if (const auto* b = std::get_if<Box>(&shape)) {
    const Eigen::Vector3d p_B = b->X_WB.inverse() * p;
    return (p_B.cwiseAbs() - b->half_extents).maxCoeff();
  }
  if (const auto* s = std::get_if<Sphere>(&shape)) return (p - s->p_WC).norm() - s->radius;
  ADD_FAILURE() << "unexpected shape " << shape_name(shape);
  return 1.0;
}

}  // namespace clearance::testing
