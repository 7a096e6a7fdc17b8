#pragma once
// Shared helpers of the Python bindings (module _clearance).
//
// Conversions from Python take any object NumPy can turn into float64 and
// check its shape here, so that a wrong size raises ValueError naming the
// field (pybind11's own Eigen caster would raise TypeError without one).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <string>

#include "clearance/geometry/shapes.h"
#include "clearance/monitor/monitor.h"

namespace clearance::python {

namespace py = pybind11;

/// A C-contiguous float64 copy (or view) of `object`.
/// @throws std::invalid_argument naming `field` if NumPy cannot convert it.
py::array_t<double, py::array::c_style | py::array::forcecast> as_float_array(const py::handle& object,
                                                                              const std::string& field);

/// Exactly 3 values (any shape with 3 elements is not accepted: (3,) only).
/// @throws std::invalid_argument naming `field`.
Eigen::Vector3d to_vector3(const py::handle& object, const std::string& field);

/// A 1-D array of any length.
/// @throws std::invalid_argument naming `field`.
Eigen::VectorXd to_vector(const py::handle& object, const std::string& field);

/// A (rows, cols) array; a negative expected size accepts any.
/// @throws std::invalid_argument naming `field`.
Eigen::MatrixXd to_matrix(const py::handle& object, const std::string& field, Eigen::Index rows, Eigen::Index cols);

/// A 4x4 homogeneous pose, or a (rotation 3x3, translation 3) pair.
/// The rotation is not checked here (the Box constructor checks it).
/// @throws std::invalid_argument naming `field`.
Eigen::Isometry3d to_pose(const py::handle& object, const std::string& field);

/// BasePose, or a sequence (x m, y m, yaw rad).
/// @throws std::invalid_argument naming `field`.
BasePose to_base_pose(const py::handle& object, const std::string& field);

/// A monitor Body with its link's name, so that a result read from Python
/// stays meaningful after the monitor moves on.
struct PyBody {
  Body body;
  std::string link_name;  ///< for BodyKind::kLink
  std::string set_name;   ///< for BodyKind::kSetElement
};

/// A MonitorPair as Python sees it.
struct PyMonitorPair {
  PairClass pair_class = PairClass::kSelf;
  PyBody a;
  PyBody b;
  SignedDistanceResult result;
  bool found = false;

  /// Back to the C++ type (for base_repulsion).
  MonitorPair to_cpp() const noexcept {
    MonitorPair pair;
    pair.pair_class = pair_class;
    pair.a = a.body;
    pair.b = b.body;
    pair.result = result;
    return pair;
  }
};

/// "(2, 3)"-style shape text for messages.
std::string shape_text(const py::array& array);

void bind_shapes(py::module_& m);
void bind_batch(py::module_& m);
void bind_robot(py::module_& m);
void bind_monitor(py::module_& m);
void bind_motion(py::module_& m);
void bind_checks(py::module_& m);

}  // namespace clearance::python
