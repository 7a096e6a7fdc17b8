// Shapes, SignedDistanceResult, signed_distance and overlaps.
//
// Shapes are immutable from Python: constructed (and validated) once, their
// attributes read back as new NumPy float64 arrays.

#include <sstream>
#include <stdexcept>

#include "bindings.h"
#include "clearance/kernels/signed_distance.h"

namespace clearance::python {
namespace {

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream text;
  text.precision(17);
  text << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return text.str();
}

// The batch row of a shape (see batch.cpp for the layouts).
Eigen::VectorXd row_of(const Sphere& s) {
  Eigen::VectorXd r(4);
  r << s.p_WC, s.radius;
  return r;
}
Eigen::VectorXd row_of(const Capsule& c) {
  Eigen::VectorXd r(7);
  r << c.p_WP, c.p_WQ, c.radius;
  return r;
}
Eigen::VectorXd row_of(const Box& b) {
  Eigen::VectorXd r(15);
  const Eigen::Matrix3d R = b.X_WB.linear();
  r.head<3>() = b.X_WB.translation();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[3 + 3 * i + j] = R(i, j);
  }
  r.tail<3>() = b.half_extents;
  return r;
}
Eigen::VectorXd row_of(const Halfspace& h) {
  Eigen::VectorXd r(4);
  r << h.n_W, h.offset;
  return r;
}

void require_supported(const Shape& a, const Shape& b, const char* function) {
  if (!is_supported_pair(a, b)) {
    throw std::invalid_argument(std::string(function) +
                                ": two half-spaces have no finite signed distance (pair not supported)");
  }
}

}  // namespace

void bind_shapes(py::module_& m) {
  py::class_<Sphere>(m, "Sphere",
                     "Ball of radius `radius` (m, >= 0) centred at `center` (m, world frame). A zero radius is a "
                     "point. Immutable.")
      .def(py::init([](const py::object& center, double radius) {
             return Sphere(to_vector3(center, "Sphere.center"), radius);
           }),
           py::arg("center"), py::arg("radius"),
           "Raises ValueError (naming the field) for a non-finite centre or a negative or non-finite radius.")
      .def_property_readonly(
          "center", [](const Sphere& s) { return Eigen::Vector3d(s.p_WC); }, "(3,) m, W")
      .def_property_readonly(
          "radius", [](const Sphere& s) { return s.radius; }, "m")
      .def_property_readonly("kind", [](const Sphere&) { return "sphere"; })
      .def(
          "row", [](const Sphere& s) { return row_of(s); }, "The signed_distance_batch row [x y z r].")
      .def("__repr__", [](const Sphere& s) {
        std::ostringstream text;
        text.precision(17);
        text << "Sphere(center=" << vector_text(s.p_WC) << ", radius=" << s.radius << ")";
        return text.str();
      });

  py::class_<Capsule>(m, "Capsule",
                      "Points within `radius` (m, >= 0) of the segment p-q (m, world frame); a zero-length "
                      "segment is a sphere. Immutable.")
      .def(py::init([](const py::object& p, const py::object& q, double radius) {
             return Capsule(to_vector3(p, "Capsule.p"), to_vector3(q, "Capsule.q"), radius);
           }),
           py::arg("p"), py::arg("q"), py::arg("radius"),
           "Raises ValueError (naming the field) for non-finite endpoints or a negative or non-finite radius.")
      .def_property_readonly(
          "p", [](const Capsule& c) { return Eigen::Vector3d(c.p_WP); }, "(3,) m, W")
      .def_property_readonly(
          "q", [](const Capsule& c) { return Eigen::Vector3d(c.p_WQ); }, "(3,) m, W")
      .def_property_readonly(
          "radius", [](const Capsule& c) { return c.radius; }, "m")
      .def_property_readonly("kind", [](const Capsule&) { return "capsule"; })
      .def(
          "row", [](const Capsule& c) { return row_of(c); }, "The signed_distance_batch row [px py pz qx qy qz r].")
      .def("__repr__", [](const Capsule& c) {
        std::ostringstream text;
        text.precision(17);
        text << "Capsule(p=" << vector_text(c.p_WP) << ", q=" << vector_text(c.p_WQ) << ", radius=" << c.radius << ")";
        return text.str();
      });

  py::class_<Box>(m, "Box",
                  "Oriented box {x_B : |x_B[i]| <= half_extents[i]} in the frame B at `pose` (4x4 X_WB: proper "
                  "rotation, translation in m). Zero half extents give a rectangle, segment or point. Immutable.")
      .def(py::init([](const py::object& pose, const py::object& half_extents) {
             return Box(to_pose(pose, "Box.pose"), to_vector3(half_extents, "Box.half_extents"));
           }),
           py::arg("pose"), py::arg("half_extents"),
           "pose: a 4x4 homogeneous matrix X_WB, or a (rotation 3x3, translation 3) pair. Raises ValueError "
           "(naming the field) for a non-rigid or non-finite pose or a negative or non-finite half extent.")
      .def(py::init([](const py::object& rotation, const py::object& translation, const py::object& half_extents) {
             Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
             X.linear() = to_matrix(rotation, "Box.rotation", 3, 3);
             X.translation() = to_vector3(translation, "Box.translation");
             return Box(X, to_vector3(half_extents, "Box.half_extents"));
           }),
           py::arg("rotation"), py::arg("translation"), py::arg("half_extents"))
      .def_property_readonly(
          "pose", [](const Box& b) { return Eigen::Matrix4d(b.X_WB.matrix()); }, "(4, 4) X_WB")
      .def_property_readonly(
          "rotation", [](const Box& b) { return Eigen::Matrix3d(b.X_WB.linear()); }, "(3, 3) R_WB")
      .def_property_readonly(
          "center", [](const Box& b) { return Eigen::Vector3d(b.X_WB.translation()); },
          "(3,) m, W: the box centre (the pose's translation)")
      .def_property_readonly(
          "half_extents", [](const Box& b) { return Eigen::Vector3d(b.half_extents); }, "(3,) m")
      .def_property_readonly("kind", [](const Box&) { return "box"; })
      .def(
          "row", [](const Box& b) { return row_of(b); },
          "The signed_distance_batch row [cx cy cz, R row-major (9), hx hy hz].")
      .def("__repr__", [](const Box& b) {
        std::ostringstream text;
        text.precision(17);
        text << "Box(center=" << vector_text(b.X_WB.translation()) << ", half_extents=" << vector_text(b.half_extents)
             << ")";
        return text.str();
      });

  py::class_<Halfspace>(m, "Halfspace",
                        "Solid half-space {p : normal . p <= offset} (world frame). The normal is normalised; "
                        "offset (m) is the boundary's distance from the origin along the unit normal. Immutable.")
      .def(py::init([](const py::object& normal, double offset) {
             return Halfspace(to_vector3(normal, "Halfspace.normal"), offset);
           }),
           py::arg("normal"), py::arg("offset"),
           "Raises ValueError for a zero or non-finite normal or a non-finite offset.")
      .def_property_readonly(
          "normal", [](const Halfspace& h) { return Eigen::Vector3d(h.n_W); }, "(3,) unit, W")
      .def_property_readonly(
          "offset", [](const Halfspace& h) { return h.offset; }, "m")
      .def_property_readonly("kind", [](const Halfspace&) { return "halfspace"; })
      .def(
          "row", [](const Halfspace& h) { return row_of(h); }, "The signed_distance_batch row [nx ny nz offset].")
      .def("__repr__", [](const Halfspace& h) {
        std::ostringstream text;
        text.precision(17);
        text << "Halfspace(normal=" << vector_text(h.n_W) << ", offset=" << h.offset << ")";
        return text.str();
      });

  py::class_<SignedDistanceResult>(
      m, "SignedDistanceResult",
      "Signed distance between shapes A and B, world frame. distance (m): > 0 separated, 0 touching, < 0 minus "
      "the penetration depth. p_WA, p_WB (m): witness points on A and B (closest, or deepest when "
      "overlapping). n_AB_W: unit normal from A to B. Invariant: p_WB - p_WA = distance * n_AB_W.")
      .def_property_readonly("distance", [](const SignedDistanceResult& r) { return r.distance; })
      .def_property_readonly("p_WA", [](const SignedDistanceResult& r) { return Eigen::Vector3d(r.p_WA); })
      .def_property_readonly("p_WB", [](const SignedDistanceResult& r) { return Eigen::Vector3d(r.p_WB); })
      .def_property_readonly("n_AB_W", [](const SignedDistanceResult& r) { return Eigen::Vector3d(r.n_AB_W); })
      .def("swapped", &SignedDistanceResult::swapped, "The same answer with A and B exchanged.")
      .def("__repr__", [](const SignedDistanceResult& r) {
        std::ostringstream text;
        text.precision(17);
        text << "SignedDistanceResult(distance=" << r.distance << ", p_WA=" << vector_text(r.p_WA)
             << ", p_WB=" << vector_text(r.p_WB) << ", n_AB_W=" << vector_text(r.n_AB_W) << ")";
        return text.str();
      });

  m.def(
      "signed_distance",
      [](const Shape& a, const Shape& b) {
        require_supported(a, b, "signed_distance");
        return signed_distance(a, b);
      },
      py::arg("a"), py::arg("b"),
      "Exact signed distance from shape a to shape b (any pair but two half-spaces, which raises ValueError).");
  m.def(
      "overlaps", [](const Shape& a, const Shape& b, double margin) { return overlaps(a, b, margin); }, py::arg("a"),
      py::arg("b"), py::arg("margin") = 0.0,
      "True when the signed distance is < margin (m). Touching shapes do not overlap with margin 0. Two "
      "half-spaces overlap unless their boundaries are parallel, facing away, at least margin apart.");
  m.def(
      "is_supported_pair", [](const Shape& a, const Shape& b) { return is_supported_pair(a, b); }, py::arg("a"),
      py::arg("b"), "True unless both shapes are half-spaces.");
}

}  // namespace clearance::python
