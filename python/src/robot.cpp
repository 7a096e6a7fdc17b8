// RobotModel, load_urdf, forward_kinematics and point_jacobian.

#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "clearance/robot/kinematics.h"
#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"

namespace clearance::python {
namespace {

// A link given by name or index.
int link_of(const RobotModel& model, const py::handle& link) {
  if (py::isinstance<py::str>(link)) return model.link_index(link.cast<std::string>());
  const int index = link.cast<int>();
  if (index < 0 || index >= model.num_links()) {
    throw std::invalid_argument("robot '" + model.name() + "': link index " + std::to_string(index) +
                                " is out of range [0, " + std::to_string(model.num_links()) + ")");
  }
  return index;
}

// Root pose X_W0 from None (identity), a base pose (x, y, yaw) or a 4x4 pose.
Eigen::Isometry3d root_pose(const py::handle& base) {
  if (base.is_none()) return Eigen::Isometry3d::Identity();
  if (py::isinstance<BasePose>(base)) return base.cast<BasePose>().to_isometry();
  const auto array = as_float_array(base, "base");
  if (array.ndim() == 1) return to_base_pose(base, "base").to_isometry();
  return to_pose(base, "base");
}

// Forward kinematics with the checked variant's messages for q, and one of
// our own for a bad root pose.
RobotState placed_state(const RobotModel& model, const py::handle& q_object, const py::handle& base) {
  const Eigen::VectorXd q = to_vector(q_object, "q");
  const Eigen::Isometry3d X_W0 = root_pose(base);
  RobotState state(model);
  if (forward_kinematics(model, state, X_W0, q) != KinematicsStatus::kOk) {
    forward_kinematics_checked(model, state, q);  // throws naming q or q[i] when q is at fault
    throw std::invalid_argument("forward_kinematics (robot '" + model.name() + "'): base pose is not finite");
  }
  return state;
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<RobotModel>(m, "RobotModel",
                         "Immutable kinematic tree with collision shapes (from load_urdf). Links in depth-first "
                         "order from the root (link 0); q holds one value per movable joint (rad or m).")
      .def_property_readonly("name", &RobotModel::name)
      .def_property_readonly("num_links", &RobotModel::num_links)
      .def_property_readonly("num_joints", &RobotModel::num_joints)
      .def_property_readonly("num_positions", &RobotModel::num_positions, "The size of q.")
      .def("position_index", &RobotModel::position_index, py::arg("joint_name"),
           "Index in q of the movable joint named joint_name; ValueError if there is none or it is fixed.")
      .def("home_configuration", &RobotModel::home_configuration,
           "Every joint at 0 clamped into its limits (rad or m): where the monitor starts.")
      .def_property_readonly(
          "link_names",
          [](const RobotModel& model) {
            std::vector<std::string> names;
            for (const Link& link : model.links()) names.push_back(link.name);
            return names;
          },
          "Every link, in model order.")
      .def_property_readonly(
          "joint_names",
          [](const RobotModel& model) {
            std::vector<std::string> names;
            for (int i = 0; i < model.num_positions(); ++i) {
              names.push_back(model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].name);
            }
            return names;
          },
          "The movable joints in q order (num_positions names, aligned with the limit arrays).")
      .def_property_readonly(
          "all_joint_names",
          [](const RobotModel& model) {
            std::vector<std::string> names;
            for (const Joint& joint : model.joints()) names.push_back(joint.name);
            return names;
          },
          "Every joint, fixed ones included, in model order.")
      .def_property_readonly(
          "lower_limits",
          [](const RobotModel& model) {
            Eigen::VectorXd v(model.num_positions());
            for (int i = 0; i < model.num_positions(); ++i) {
              v[i] = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits.lower;
            }
            return v;
          },
          "(num_positions,) rad or m; -inf for continuous joints.")
      .def_property_readonly(
          "upper_limits",
          [](const RobotModel& model) {
            Eigen::VectorXd v(model.num_positions());
            for (int i = 0; i < model.num_positions(); ++i) {
              v[i] = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits.upper;
            }
            return v;
          },
          "(num_positions,) rad or m; +inf for continuous joints.")
      .def_property_readonly(
          "velocity_limits",
          [](const RobotModel& model) {
            Eigen::VectorXd v(model.num_positions());
            for (int i = 0; i < model.num_positions(); ++i) {
              v[i] = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))].limits.velocity;
            }
            return v;
          },
          "(num_positions,) rad/s or m/s; +inf where the URDF gives none.")
      .def_property_readonly(
          "joints",
          [](const RobotModel& model) {
            py::list out;
            for (const Joint& joint : model.joints()) {
              py::dict d;
              d["name"] = joint.name;
              d["type"] = joint_type_name(joint.type);
              d["parent"] = model.links()[static_cast<std::size_t>(joint.parent_link)].name;
              d["child"] = model.links()[static_cast<std::size_t>(joint.child_link)].name;
              d["q_index"] = joint.q_index >= 0 ? py::object(py::int_(joint.q_index)) : py::object(py::none());
              d["origin"] = Eigen::Matrix4d(joint.X_PJ.matrix());
              d["axis"] = Eigen::Vector3d(joint.axis_J);
              d["lower"] = joint.limits.lower;
              d["upper"] = joint.limits.upper;
              d["velocity"] = joint.limits.velocity;
              out.append(d);
            }
            return out;
          },
          "Every joint as a dict: name, type, parent and child link names, q_index (None if fixed), origin "
          "(4x4 X_PJ), axis (in J), lower, upper, velocity.")
      .def(
          "collisions",
          [](const RobotModel& model, const py::object& link) {
            py::list out;
            const Link& l = model.links()[static_cast<std::size_t>(link_of(model, link))];
            for (const CollisionElement& element : l.collisions) {
              py::dict d;
              d["name"] = element.name;
              d["shape"] = element.shape_L;
              d["source"] = geometry_source_name(element.source);
              d["mesh_file"] = element.mesh_file;
              out.append(d);
            }
            return out;
          },
          py::arg("link"),
          "The link's collision elements (link given by name or index) as dicts: name, shape (in the link "
          "frame L), source ('sphere', 'box', 'cylinder', 'mesh', 'direct'), mesh_file.")
      .def("link_index", &RobotModel::link_index, py::arg("name"), "Raises ValueError for an unknown link.")
      .def_property_readonly("disabled_pairs", &RobotModel::disabled_pairs,
                             "Link index pairs (i < j) never checked for self-collision (adjacent + SRDF).")
      .def_property_readonly("adjacent_pairs", &RobotModel::adjacent_pairs, "Parent-child link index pairs (i < j).")
      .def(
          "within_limits",
          [](const RobotModel& model, const py::object& q) { return within_limits(model, to_vector(q, "q")); },
          py::arg("q"))
      .def("__repr__", [](const RobotModel& model) {
        return "RobotModel('" + model.name() + "', " + std::to_string(model.num_links()) + " links, " +
               std::to_string(model.num_positions()) + " positions)";
      });

  m.def(
      "load_urdf",
      [](const std::string& path, const std::vector<std::string>& package_paths, const std::string& srdf,
         bool strict_srdf) {
        UrdfOptions options;
        options.package_paths = package_paths;
        RobotModel model = load_urdf(path, options);
        if (!srdf.empty()) {
          std::vector<DisabledCollision> skipped;
          model = apply_srdf(model, srdf, SrdfOptions{strict_srdf}, &skipped);
          if (!skipped.empty()) {
            PyErr_WarnEx(PyExc_UserWarning, ("skipped SRDF pairs:\n" + describe_skipped(skipped)).c_str(), 1);
          }
        }
        return model;
      },
      py::arg("path"), py::arg("package_paths") = std::vector<std::string>{}, py::arg("srdf") = std::string(),
      py::arg("strict_srdf") = false,
      "Reads a URDF (every <collision> becomes a primitive in its link frame: spheres and boxes as given, "
      "cylinders as the enclosing capsule, meshes fitted with boxes or capsules). package_paths: folders "
      "holding ROS packages for package:// URIs. srdf: an SRDF (e.g. from `clearance collision-matrix`) whose "
      "<disable_collisions> pairs are not checked; pairs naming links the robot lacks are skipped with a "
      "UserWarning, or refused with strict_srdf. Raises ValueError naming the file, link or joint.");

  m.def(
      "forward_kinematics",
      [](const RobotModel& model, const py::object& q, const py::object& base) {
        const RobotState state = placed_state(model, q, base);
        py::array_t<double> poses({static_cast<py::ssize_t>(model.num_links()), py::ssize_t{4}, py::ssize_t{4}});
        auto view = poses.mutable_unchecked<3>();
        for (int l = 0; l < model.num_links(); ++l) {
          const Eigen::Matrix4d X = state.X_WL[static_cast<std::size_t>(l)].matrix();
          for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) view(l, i, j) = X(i, j);
          }
        }
        return poses;
      },
      py::arg("model"), py::arg("q"), py::arg("base") = py::none(),
      "Link poses X_WL as a (num_links, 4, 4) array, link order as model.link_names. q: num_positions values "
      "(rad or m). base: None (root at the world origin), (x, y, yaw) in m, m, rad, a BasePose, or a 4x4 root "
      "pose X_W0. Raises ValueError naming q, q[i] (joint NAME) or the base.");

  m.def(
      "point_jacobian",
      [](const RobotModel& model, const py::object& q, const py::object& link, const py::object& p_WQ,
         const py::object& base) {
        const RobotState state = placed_state(model, q, base);
        return Eigen::MatrixXd(point_jacobian_checked(model, state, link_of(model, link), to_vector3(p_WQ, "p_WQ")));
      },
      py::arg("model"), py::arg("q"), py::arg("link"), py::arg("p_WQ"), py::arg("base") = py::none(),
      "6 x num_positions geometric Jacobian of the point p_WQ (m, W) fixed to `link` (name or index): rows 0-2 "
      "its linear velocity, rows 3-5 the link's angular velocity, both in W.");
}

}  // namespace clearance::python
