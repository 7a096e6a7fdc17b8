// The extension module _clearance: `import clearance` re-exports it
// (python/clearance/__init__.py). Units: metres, radians, seconds; every pose
// and point in the world frame W unless a name says otherwise.
//
// Errors: the C++ library throws std::invalid_argument (or a type derived
// from it) naming the field; pybind11 maps it to ValueError with the same
// message.

#include <sstream>
#include <stdexcept>

#include "bindings.h"
#include "view.h"

namespace clearance::python {

py::array_t<double, py::array::c_style | py::array::forcecast> as_float_array(const py::handle& object,
                                                                              const std::string& field) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  if (object.is_none()) throw std::invalid_argument(field + ": expected numbers, got None");
  Array array = Array::ensure(object);
  if (!array) {
    PyErr_Clear();
    throw std::invalid_argument(field + ": cannot be converted to an array of float64 (got " +
                                std::string(py::str(py::type::of(object).attr("__name__"))) + ")");
  }
  return array;
}

std::string shape_text(const py::array& array) {
  std::ostringstream text;
  text << "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    if (i > 0) text << ", ";
    text << array.shape(i);
  }
  if (array.ndim() == 1) text << ",";
  text << ")";
  return text.str();
}

Eigen::Vector3d to_vector3(const py::handle& object, const std::string& field) {
  const auto array = as_float_array(object, field);
  if (array.ndim() != 1 || array.shape(0) != 3) {
    throw std::invalid_argument(field + ": expected 3 values, got shape " + shape_text(array));
  }
  return Eigen::Vector3d(array.at(0), array.at(1), array.at(2));
}

Eigen::VectorXd to_vector(const py::handle& object, const std::string& field) {
  const auto array = as_float_array(object, field);
  if (array.ndim() != 1) throw std::invalid_argument(field + ": expected a 1-D array, got shape " + shape_text(array));
  Eigen::VectorXd v(array.shape(0));
  for (py::ssize_t i = 0; i < array.shape(0); ++i) v[i] = array.at(i);
  return v;
}

Eigen::MatrixXd to_matrix(const py::handle& object, const std::string& field, Eigen::Index rows, Eigen::Index cols) {
  const auto array = as_float_array(object, field);
  if (array.ndim() != 2 || (rows >= 0 && array.shape(0) != rows) || (cols >= 0 && array.shape(1) != cols)) {
    std::ostringstream expected;
    expected << "(" << (rows >= 0 ? std::to_string(rows) : std::string("N")) << ", "
             << (cols >= 0 ? std::to_string(cols) : std::string("M")) << ")";
    throw std::invalid_argument(field + ": expected shape " + expected.str() + ", got " + shape_text(array));
  }
  Eigen::MatrixXd out(array.shape(0), array.shape(1));
  const auto view = array.unchecked<2>();
  for (py::ssize_t i = 0; i < array.shape(0); ++i) {
    for (py::ssize_t j = 0; j < array.shape(1); ++j) out(i, j) = view(i, j);
  }
  return out;
}

Eigen::Isometry3d to_pose(const py::handle& object, const std::string& field) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (py::isinstance<py::tuple>(object) || py::isinstance<py::list>(object)) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(object);
    if (pair.size() != 2) {
      throw std::invalid_argument(field + ": expected a 4x4 matrix or a (rotation 3x3, translation 3) pair");
    }
    X.linear() = to_matrix(pair[0], field + ".rotation", 3, 3);
    X.translation() = to_vector3(pair[1], field + ".translation");
    return X;
  }
  X.matrix() = to_matrix(object, field, 4, 4);
  return X;
}

BasePose to_base_pose(const py::handle& object, const std::string& field) {
  if (py::isinstance<BasePose>(object)) return object.cast<BasePose>();
  const Eigen::Vector3d v = to_vector3(object, field + " (x, y, yaw)");
  return BasePose{v.x(), v.y(), v.z()};
}

}  // namespace clearance::python

PYBIND11_MODULE(_clearance, m) {
  namespace cp = clearance::python;
  m.doc() =
      "clearance: exact signed distance between spheres, capsules, boxes and half-spaces, a collision "
      "monitor for mobile manipulators, movement generation and a scenario simulator. Units: metres, "
      "radians, seconds; world frame W.";
  cp::bind_shapes(m);
  cp::bind_batch(m);
  cp::bind_robot(m);
  cp::bind_monitor(m);
  cp::bind_motion(m);
  cp::bind_checks(m);
  cp::bind_view(m);
}
