// Monitor, its results (MonitorPair, Body) and BasePose.
//
// Results are converted to small Python objects that carry names (link name,
// obstacle handle), so they stay meaningful after the monitor moves on.
// A Monitor is not thread-safe from Python: do not call update or change
// obstacles from one thread while another queries the same monitor
// (class_minimums_batch runs without the GIL).

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "clearance/monitor/gradient.h"
#include "clearance/monitor/shape_set.h"
#include "clearance/perception/point_cloud.h"

namespace clearance::python {
namespace {

PyBody to_py(const Monitor& monitor, const Body& body) {
  PyBody out{body, {}, {}};
  if (body.kind == BodyKind::kLink) out.link_name = monitor.model().links()[static_cast<std::size_t>(body.link)].name;
  if (body.kind == BodyKind::kSetElement) out.set_name = monitor.obstacle_set_name(body.obstacle_set);
  return out;
}

PyMonitorPair to_py(const Monitor& monitor, const MonitorPair& pair) {
  PyMonitorPair out;
  out.pair_class = pair.pair_class;
  out.a = to_py(monitor, pair.a);
  out.b = to_py(monitor, pair.b);
  out.result = pair.result;
  out.found = pair.found();
  return out;
}

const char* body_kind_name(BodyKind kind) {
  switch (kind) {
    case BodyKind::kNone:
      return "none";
    case BodyKind::kLink:
      return "link";
    case BodyKind::kObstacle:
      return "obstacle";
    case BodyKind::kSetElement:
      return "set_element";
  }
  return "?";
}

PairClass parse_pair_class(const std::string& name) {
  for (int c = 0; c < kNumPairClasses; ++c) {
    if (name == pair_class_name(static_cast<PairClass>(c))) return static_cast<PairClass>(c);
  }
  throw std::invalid_argument("pair_class is '" + name +
                              "', expected 'self', 'arm_arm', 'arm_base', 'arm_obstacle' or 'base_obstacle'");
}

int link_of(const Monitor& monitor, const py::handle& link) {
  const RobotModel& model = monitor.model();
  if (py::isinstance<py::str>(link)) return model.link_index(link.cast<std::string>());
  const int index = link.cast<int>();
  if (index < 0 || index >= model.num_links()) {
    throw std::invalid_argument("monitor: link index " + std::to_string(index) + " is out of range [0, " +
                                std::to_string(model.num_links()) + ")");
  }
  return index;
}

py::object optional_int(bool present, long long value) {
  return present ? py::object(py::int_(value)) : py::object(py::none());
}

// Python sees a handle as one int: generation * 2^32 + id, so a handle kept
// past its obstacle's removal never names the obstacle that reused its id.
long long handle_to_int(ObstacleHandle h) {
  return static_cast<long long>(h.generation) * (1LL << 32) + static_cast<long long>(h.id);
}
ObstacleHandle handle_from_int(long long value) {
  if (value < 0 || value >= (1LL << 62)) return ObstacleHandle{};  // names no obstacle
  return ObstacleHandle{static_cast<int>(value % (1LL << 32)), static_cast<std::uint32_t>(value / (1LL << 32))};
}

MonitorOptions parse_arms(const py::object& arms) {
  MonitorOptions options;
  if (arms.is_none()) return options;
  if (py::isinstance<py::dict>(arms)) {
    for (const auto& item : arms.cast<py::dict>()) {
      options.arms.push_back(ArmSpec{item.first.cast<std::string>(), item.second.cast<std::string>()});
    }
    return options;
  }
  for (const auto& item : arms) {
    const auto pair = item.cast<std::pair<std::string, std::string>>();
    options.arms.push_back(ArmSpec{pair.first, pair.second});
  }
  return options;
}

// N x 5 class minima for N configurations (see bind_monitor's docstring).
py::array_t<double> class_minimums_batch(Monitor& monitor, const py::object& Q_object, const py::object& bases_object) {
  const RobotModel& model = monitor.model();
  const py::ssize_t n_q = model.num_positions();
  const auto Q = as_float_array(Q_object, "class_minimums_batch: Q");  // C-contiguous: row i at i * n_q
  if (Q.ndim() != 2 || Q.shape(1) != n_q) {
    throw std::invalid_argument("class_minimums_batch: Q: expected shape (N, " + std::to_string(n_q) + "), got " +
                                shape_text(Q));
  }
  const py::ssize_t n = Q.shape(0);
  std::vector<BasePose> bases(static_cast<std::size_t>(n));
  if (!bases_object.is_none()) {
    const auto array = as_float_array(bases_object, "class_minimums_batch: bases");
    if (array.ndim() == 1) {
      const BasePose one = to_base_pose(bases_object, "class_minimums_batch: bases");
      std::fill(bases.begin(), bases.end(), one);
    } else {
      if (array.ndim() != 2 || array.shape(0) != n || array.shape(1) != 3) {
        throw std::invalid_argument("class_minimums_batch: bases: expected shape (" + std::to_string(n) + ", 3), got " +
                                    shape_text(array));
      }
      const auto view = array.unchecked<2>();
      for (py::ssize_t i = 0; i < n; ++i)
        bases[static_cast<std::size_t>(i)] = BasePose{view(i, 0), view(i, 1), view(i, 2)};
    }
  }
  // Every row is checked before the monitor moves, so a bad row changes nothing.
  const double* q_data = Q.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t j = 0; j < n_q; ++j) {
      if (!std::isfinite(q_data[i * n_q + j])) {
        throw std::invalid_argument(
            "class_minimums_batch: Q[" + std::to_string(i) + ", " + std::to_string(j) + "] (joint " +
            model.joints()[static_cast<std::size_t>(model.joint_of_position(static_cast<int>(j)))].name +
            ") is not finite");
      }
    }
    const BasePose& b = bases[static_cast<std::size_t>(i)];
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.yaw)) {
      throw std::invalid_argument("class_minimums_batch: bases[" + std::to_string(i) + "] (x, y, yaw) is not finite");
    }
  }
  py::array_t<double> out({n, static_cast<py::ssize_t>(kNumPairClasses)});
  double* data = out.mutable_data();
  py::ssize_t failed = -1;
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Eigen::Map<const Eigen::VectorXd> q(q_data + i * n_q, n_q);
      if (monitor.update(q, bases[static_cast<std::size_t>(i)]) != KinematicsStatus::kOk) {
        failed = i;
        break;
      }
      const ClassMinimums minima = monitor.closest_by_class();
      for (int c = 0; c < kNumPairClasses; ++c) {
        data[i * kNumPairClasses + c] = minima[static_cast<std::size_t>(c)].distance();
      }
    }
  }
  if (failed >= 0) {
    throw std::invalid_argument("class_minimums_batch: row " + std::to_string(failed) + " was refused by the monitor");
  }
  return out;
}

/// An N x 3 float64 array (m) as a C-contiguous view, copied only when it is
/// not one already.
py::array_t<double, py::array::c_style | py::array::forcecast> as_points(const py::object& points,
                                                                         const std::string& field) {
  auto array = as_float_array(points, field);
  if (array.ndim() != 2 || array.shape(1) != 3) {
    throw std::invalid_argument(field + ": expected shape (N, 3), got " + shape_text(array));
  }
  return array;
}

void build_cloud(PointCloud& cloud, const py::object& points, double radius, const py::object& X_WS) {
  const auto array = as_points(points, "points");
  const std::size_t n = static_cast<std::size_t>(array.shape(0));
  if (X_WS.is_none()) {
    cloud.build(array.data(), n, radius);
  } else {
    cloud.build(array.data(), n, to_pose(X_WS, "X_WS"), radius);
  }
}

/// The index of the monitor's obstacle set `name`, added when new.
int obstacle_set_named(Monitor& monitor, const std::string& name) {
  for (int k = 0; k < monitor.num_obstacle_sets(); ++k) {
    if (monitor.obstacle_set_name(k) == name) return k;
  }
  return monitor.add_obstacle_set(name);
}

/// Attaches `set_object` (a PointCloud or a ShapeSet) to set `name` and
/// keeps a reference in the monitor's `_obstacle_sets` dict, replacing the
/// one before, so Python frees a set once nothing attaches it.
void attach_set(Monitor& monitor, py::object self, const std::string& name, const py::object& set_object) {
  const int k = obstacle_set_named(monitor, name);
  if (!py::hasattr(self, "_obstacle_sets")) self.attr("_obstacle_sets") = py::dict();
  py::dict held = self.attr("_obstacle_sets");
  if (set_object.is_none()) {
    monitor.attach_point_cloud(k, nullptr);
    if (held.contains(name)) held.attr("pop")(name);
    return;
  }
  if (py::isinstance<PointCloud>(set_object)) {
    monitor.attach_point_cloud(k, &set_object.cast<const PointCloud&>());
  } else if (py::isinstance<ShapeSet>(set_object)) {
    monitor.attach_shape_set(k, &set_object.cast<const ShapeSet&>());
  } else {
    throw std::invalid_argument("attach_obstacle_set: expected a PointCloud, a ShapeSet or None");
  }
  held[py::str(name)] = set_object;
}

}  // namespace

void bind_monitor(py::module_& m) {
  py::class_<PointCloud>(m, "PointCloud",
                         "Points (m) as obstacle spheres of one radius, in a tree for exact distance queries. "
                         "Non-finite points and points beyond 1e5 m are dropped and counted.")
      .def(py::init([](const py::object& points, double radius, const py::object& X_WS) {
             PointCloud cloud;
             build_cloud(cloud, points, radius, X_WS);
             return cloud;
           }),
           py::arg("points"), py::arg("radius") = 0.0, py::arg("X_WS") = py::none(),
           "points: (N, 3) array (m) in the world frame, or in a sensor frame S whose pose X_WS (4x4) is given. "
           "The points are read once (no copy when already float64 and C-contiguous).")
      .def("build", &build_cloud, py::arg("points"), py::arg("radius") = 0.0, py::arg("X_WS") = py::none(),
           "Rebuilds in place (reusing its memory). Do not rebuild a cloud a monitor is querying from another thread.")
      .def_property_readonly("size", &PointCloud::size, "Points kept.")
      .def_property_readonly("dropped_points", &PointCloud::dropped_points)
      .def_property_readonly("input_size", &PointCloud::input_size)
      .def_property_readonly("radius", &PointCloud::radius)
      .def(
          "point", [](const PointCloud& c, std::size_t i) { return c.point(i); }, py::arg("index"),
          "World centre of input point i (NaN for a dropped one).")
      .def(
          "closest",
          [](const PointCloud& c, const Shape& shape) -> py::object {
            PointHit hit;
            if (!c.closest(shape, std::numeric_limits<double>::infinity(), &hit)) return py::none();
            return py::make_tuple(hit.index, hit.result);
          },
          py::arg("shape"), "(input index, SignedDistanceResult) of the point nearest the shape, or None.");

  py::class_<ShapeSet>(m, "ShapeSet", "Primitive shapes (W) as one obstacle set, e.g. an OctoMap's voxel boxes.")
      .def(py::init([](const std::vector<Shape>& shapes) {
             ShapeSet set;
             set.build(shapes);
             return set;
           }),
           py::arg("shapes"))
      .def_property_readonly("size", &ShapeSet::size);

  py::class_<BasePose>(m, "BasePose", "Planar base pose in W: x (m), y (m), yaw (rad, about +z).")
      .def(py::init<>())
      .def(py::init([](double x, double y, double yaw) {
             return BasePose{x, y, yaw};
           }),
           py::arg("x"), py::arg("y"), py::arg("yaw"))
      .def_readwrite("x", &BasePose::x)
      .def_readwrite("y", &BasePose::y)
      .def_readwrite("yaw", &BasePose::yaw)
      .def(
          "matrix", [](const BasePose& p) { return Eigen::Matrix4d(p.to_isometry().matrix()); },
          "The root pose X_W0 as a 4x4 matrix.")
      .def("__iter__", [](const BasePose& p) { return py::iter(py::make_tuple(p.x, p.y, p.yaw)); })
      .def("__repr__", [](const BasePose& p) {
        std::ostringstream text;
        text.precision(17);
        text << "BasePose(x=" << p.x << ", y=" << p.y << ", yaw=" << p.yaw << ")";
        return text.str();
      });

  py::class_<PyBody>(m, "Body", "One side of a monitor pair: a link's collision element, or an obstacle.")
      .def_property_readonly(
          "kind", [](const PyBody& b) { return body_kind_name(b.body.kind); }, "'link', 'obstacle' or 'none'")
      .def_property_readonly(
          "link",
          [](const PyBody& b) {
            return b.body.kind == BodyKind::kLink ? py::object(py::str(b.link_name)) : py::object(py::none());
          },
          "Link name, or None.")
      .def_property_readonly("link_index",
                             [](const PyBody& b) { return optional_int(b.body.kind == BodyKind::kLink, b.body.link); })
      .def_property_readonly(
          "element", [](const PyBody& b) { return optional_int(b.body.kind == BodyKind::kLink, b.body.element); },
          "Index into the link's collision elements, or None.")
      .def_property_readonly(
          "obstacle",
          [](const PyBody& b) {
            return optional_int(b.body.kind == BodyKind::kObstacle, handle_to_int(b.body.obstacle));
          },
          "Obstacle handle, or None.")
      .def_property_readonly(
          "obstacle_set",
          [](const PyBody& b) {
            return b.body.kind == BodyKind::kSetElement ? py::object(py::str(b.set_name)) : py::object(py::none());
          },
          "Name of the obstacle set, or None.")
      .def_property_readonly(
          "set_element",
          [](const PyBody& b) {
            return optional_int(b.body.kind == BodyKind::kSetElement, static_cast<long long>(b.body.set_element));
          },
          "Index of the point (input row) or shape in its obstacle set, or None.")
      .def("__repr__", [](const PyBody& b) {
        if (b.body.kind == BodyKind::kLink) {
          return "Body(link='" + b.link_name + "', element=" + std::to_string(b.body.element) + ")";
        }
        if (b.body.kind == BodyKind::kObstacle) return "Body(obstacle=" + std::to_string(handle_to_int(b.body.obstacle)) + ")";
        if (b.body.kind == BodyKind::kSetElement) {
          return "Body(obstacle_set='" + b.set_name + "', set_element=" + std::to_string(b.body.set_element) + ")";
        }
        return std::string("Body(none)");
      });

  py::class_<PyMonitorPair>(m, "MonitorPair",
                            "A pair and its signed distance, from a (always a link) to b, world frame. When no "
                            "pair exists, found is False, both bodies are 'none' and distance is +inf.")
      .def_property_readonly("pair_class", [](const PyMonitorPair& p) { return pair_class_name(p.pair_class); })
      .def_readonly("a", &PyMonitorPair::a)
      .def_readonly("b", &PyMonitorPair::b)
      .def_readonly("found", &PyMonitorPair::found)
      .def_readonly("result", &PyMonitorPair::result)
      .def_property_readonly(
          "distance", [](const PyMonitorPair& p) { return p.result.distance; }, "m")
      .def_property_readonly("p_WA", [](const PyMonitorPair& p) { return Eigen::Vector3d(p.result.p_WA); })
      .def_property_readonly("p_WB", [](const PyMonitorPair& p) { return Eigen::Vector3d(p.result.p_WB); })
      .def_property_readonly("n_AB_W", [](const PyMonitorPair& p) { return Eigen::Vector3d(p.result.n_AB_W); })
      .def("__repr__", [](const PyMonitorPair& p) {
        std::ostringstream text;
        text.precision(17);
        text << "MonitorPair(" << pair_class_name(p.pair_class) << ", distance=" << p.result.distance << ")";
        return text.str();
      });

  py::class_<Monitor>(m, "Monitor", py::dynamic_attr(),
                      "Collision monitor: a robot (arms on a planar base) among obstacles, world frame, metres "
                      "and radians. Pair classes: 'self', 'arm_arm', 'arm_base', 'arm_obstacle', "
                      "'base_obstacle'. Not thread-safe from Python.")
      .def(py::init([](const RobotModel& model, const py::object& arms) { return Monitor(model, parse_arms(arms)); }),
           py::arg("model"), py::arg("arms") = py::none(),
           "arms: None (found from the URDF tree), a dict {name: root_link}, or (name, root_link) pairs. The "
           "robot starts at q = 0, base (0, 0, 0). Raises ValueError naming the arm or link.")
      .def(
          "add_obstacle", [](Monitor& monitor, const Shape& shape) { return handle_to_int(monitor.add_obstacle(shape)); },
          py::arg("shape"),
          "Adds an obstacle (shape in W); returns its handle, an int that no later obstacle of this monitor gets.")
      .def(
          "move_obstacle",
          [](Monitor& monitor, long long handle, const Shape& shape) {
            monitor.move_obstacle(handle_from_int(handle), shape);
          },
          py::arg("handle"), py::arg("shape"), "Replaces the obstacle's shape. ValueError for an unknown handle.")
      .def(
          "remove_obstacle", [](Monitor& monitor, long long handle) { monitor.remove_obstacle(handle_from_int(handle)); },
          py::arg("handle"), "ValueError for an unknown handle.")
      .def("clear_obstacles", &Monitor::clear_obstacles)
      .def(
          "set_point_cloud",
          [](py::object self, const py::object& points, double radius, const std::string& name,
             const py::object& X_WS) {
            Monitor& monitor = self.cast<Monitor&>();
            auto cloud = py::cast(PointCloud());
            build_cloud(cloud.cast<PointCloud&>(), points, radius, X_WS);
            attach_set(monitor, self, name, cloud);
          },
          py::arg("points"), py::arg("radius") = 0.0, py::arg("name") = "point_cloud", py::arg("X_WS") = py::none(),
          "Makes the (N, 3) points (m; world frame, or sensor frame with its 4x4 pose X_WS) the obstacle set "
          "`name` (added when new), each a sphere of `radius` (m). Replaces what that set held. Bodies of its "
          "points have kind 'set_element', obstacle_set = name and set_element = the point's row.")
      .def(
          "attach_obstacle_set",
          [](py::object self, const std::string& name, const py::object& set_object) {
            attach_set(self.cast<Monitor&>(), self, name, set_object);
          },
          py::arg("name"), py::arg("set"),
          "Makes a PointCloud or ShapeSet (or None: empty) the obstacle set `name` (added when new); the "
          "monitor keeps a reference to it.")
      .def_property_readonly(
          "obstacle_sets",
          [](const Monitor& monitor) {
            std::vector<std::string> names;
            for (int k = 0; k < monitor.num_obstacle_sets(); ++k) names.push_back(monitor.obstacle_set_name(k));
            return names;
          },
          "Names of the obstacle sets, in the order of the distance matrices' last columns.")
      .def(
          "contains", [](const Monitor& monitor, long long handle) { return monitor.contains(handle_from_int(handle)); },
          py::arg("handle"))
      .def(
          "obstacle", [](const Monitor& monitor, long long handle) { return monitor.obstacle(handle_from_int(handle)); },
          py::arg("handle"), "The obstacle's shape (W).")
      .def_property_readonly("num_obstacles", &Monitor::num_obstacles)
      .def_property_readonly(
          "obstacle_handles",
          [](const Monitor& monitor) {
            std::vector<long long> ids;
            for (const ObstacleHandle h : monitor.obstacle_handles()) ids.push_back(handle_to_int(h));
            return ids;
          },
          "Current handles, in the order of the distance matrices' columns.")
      .def(
          "update",
          [](Monitor& monitor, const py::object& q, const py::object& base) {
            monitor.update_checked(to_vector(q, "q"), to_base_pose(base, "base"));
          },
          py::arg("q"), py::arg("base") = py::make_tuple(0.0, 0.0, 0.0),
          "Places the robot: q (num_positions values, rad or m), base (x m, y m, yaw rad) or a BasePose. Raises "
          "ValueError naming q, q[i] (joint NAME) or the base pose; nothing changes then.")
      .def(
          "closest",
          [](const Monitor& monitor, const py::object& pair_class) {
            if (pair_class.is_none()) return to_py(monitor, monitor.closest());
            return to_py(monitor, monitor.closest(parse_pair_class(pair_class.cast<std::string>())));
          },
          py::arg("pair_class") = py::none(), "The closest pair over every class, or of one class (by name).")
      .def(
          "distance_gradient",
          [](const Monitor& monitor, const PyMonitorPair& pair) {
            const Eigen::Index n = monitor.model().num_positions();
            Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
            Eigen::VectorXd d_dq(n);
            Eigen::Vector3d d_dbase;
            if (!distance_gradient(monitor, J, pair.to_cpp(), d_dq, &d_dbase)) {
              throw std::invalid_argument(
                  "distance_gradient: pair has no gradient (found is False, or its distance, witnesses or normal "
                  "are not finite, or its link is not this monitor's)");
            }
            return py::make_tuple(d_dq, d_dbase);
          },
          py::arg("pair"),
          "(d_dq, d_dbase) of a pair from this monitor's last update: d(signed distance)/dq (num_positions, model "
          "order) and d/d(base x, y, yaw), both n_AB_W . (J_B(p_WB) - J_A(p_WA)); positive moves the bodies "
          "apart. Where witnesses are not unique (parallel features, touching) it is the one-sided gradient through "
          "the kernel's witnesses. Raises ValueError when the pair has none.")
      .def(
          "closest_by_class",
          [](const Monitor& monitor) {
            const ClassMinimums minima = monitor.closest_by_class();
            py::dict out;
            for (int c = 0; c < kNumPairClasses; ++c) {
              out[pair_class_name(static_cast<PairClass>(c))] = to_py(monitor, minima[static_cast<std::size_t>(c)]);
            }
            return out;
          },
          "{class name: MonitorPair} for the five classes.")
      .def(
          "closest_per_link",
          [](const Monitor& monitor) {
            std::vector<MonitorPair> pairs;
            monitor.closest_per_link(pairs);
            std::vector<PyMonitorPair> out;
            out.reserve(pairs.size());
            for (const MonitorPair& p : pairs) out.push_back(to_py(monitor, p));
            return out;
          },
          "One MonitorPair per link (model order): the closest pair with that link as body a, over every "
          "class; found is False for links without geometry or partners.")
      .def(
          "pairs_within",
          [](const Monitor& monitor, double max_distance) {
            std::vector<MonitorPair> pairs;
            monitor.pairs_within(max_distance, pairs);
            std::vector<PyMonitorPair> out;
            out.reserve(pairs.size());
            for (const MonitorPair& p : pairs) out.push_back(to_py(monitor, p));
            return out;
          },
          py::arg("max_distance"), "Every checked pair at signed distance <= max_distance (m), in no order.")
      .def(
          "distance_matrices",
          [](const Monitor& monitor) {
            DistanceMatrices matrices;
            monitor.distance_matrices(matrices);
            py::dict out;
            out["link_obstacle"] = matrices.link_obstacle;
            out["link_link"] = matrices.link_link;
            out["base_obstacle"] = matrices.base_obstacle;
            return out;
          },
          "Signed distances (m) as arrays: 'link_obstacle' (num_links x num_obstacles, columns in "
          "obstacle_handles order, then one per obstacle set), 'link_link' (num_links x num_links, symmetric, +inf on the diagonal and for "
          "skipped pairs), 'base_obstacle' (base_links x num_obstacles).")
      .def_property_readonly("model", &Monitor::model, py::return_value_policy::reference_internal)
      .def(
          "link_poses",
          [](const Monitor& monitor) {
            const auto& X = monitor.state().X_WL;
            py::array_t<double> poses({static_cast<py::ssize_t>(X.size()), py::ssize_t{4}, py::ssize_t{4}});
            auto view = poses.mutable_unchecked<3>();
            for (std::size_t l = 0; l < X.size(); ++l) {
              const Eigen::Matrix4d M = X[l].matrix();
              for (int i = 0; i < 4; ++i) {
                for (int j = 0; j < 4; ++j) view(static_cast<py::ssize_t>(l), i, j) = M(i, j);
              }
            }
            return poses;
          },
          "Link poses X_WL of the last update, (num_links, 4, 4).")
      .def_property_readonly("arm_names", &Monitor::arm_names)
      .def(
          "arm_of_link",
          [](const Monitor& monitor, const py::object& link) {
            const int arm = monitor.arm_of_link(link_of(monitor, link));
            return arm < 0 ? py::object(py::none())
                           : py::object(py::str(monitor.arm_names()[static_cast<std::size_t>(arm)]));
          },
          py::arg("link"), "The arm's name, or None for a base link (link by name or index).")
      .def_property_readonly(
          "base_links",
          [](const Monitor& monitor) {
            std::vector<std::string> names;
            for (const int l : monitor.base_links())
              names.push_back(monitor.model().links()[static_cast<std::size_t>(l)].name);
            return names;
          },
          "Names of the base's links, model order (the rows of 'base_obstacle').")
      .def_property_readonly("num_robot_pairs", &Monitor::num_robot_pairs)
      .def(
          "checked_link_pairs",
          [](const Monitor& monitor) {
            std::vector<std::pair<std::string, std::string>> out;
            const auto& links = monitor.model().links();
            for (const auto& [i, j] : monitor.checked_link_pairs()) {
              out.emplace_back(links[static_cast<std::size_t>(i)].name, links[static_cast<std::size_t>(j)].name);
            }
            return out;
          },
          "Link name pairs (model order) with at least one element pair checked.")
      .def(
          "element_shape",
          [](const Monitor& monitor, const py::object& link, int element) {
            const int l = link_of(monitor, link);
            const int count = static_cast<int>(monitor.model().links()[static_cast<std::size_t>(l)].collisions.size());
            if (element < 0 || element >= count) {
              throw std::invalid_argument("monitor: element " + std::to_string(element) + " of link '" +
                                          monitor.model().links()[static_cast<std::size_t>(l)].name +
                                          "' is out of range [0, " + std::to_string(count) + ")");
            }
            return monitor.element_shape(l, element);
          },
          py::arg("link"), py::arg("element"),
          "World-frame shape of a link's collision element (link by name or index) at the last update.")
      .def(
          "body_name", [](const Monitor& monitor, const PyBody& body) { return monitor.body_name(body.body); },
          py::arg("body"), "'link NAME', 'obstacle ID' or 'none'.")
      .def("class_minimums_batch", &class_minimums_batch, py::arg("Q"), py::arg("bases") = py::none(),
           R"doc(Class minima for N configurations, in one call.

Q: N x num_positions joint values (rad or m); bases: N x 3 rows (x m, y m, yaw rad), one row (x, y, yaw)
for all, or None for (0, 0, 0). Returns an N x 5 array: row i holds the signed distances (m) of
closest_by_class() after update(Q[i], bases[i]), columns in the order self, arm_arm, arm_base,
arm_obstacle, base_obstacle; +inf where a class has no pair. The loop runs in C++ without the GIL.
Every row is checked first (ValueError naming Q[i, j] and its joint, or bases[i]); afterwards the
monitor stays at the last row.)doc");

  py::tuple classes(kNumPairClasses);
  for (int c = 0; c < kNumPairClasses; ++c)
    classes[static_cast<std::size_t>(c)] = pair_class_name(static_cast<PairClass>(c));
  m.attr("PAIR_CLASSES") = classes;
}

}  // namespace clearance::python
