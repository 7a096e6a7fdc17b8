// Motion (Dmp, obstacle_term, BaseController, integrate_unicycle) and the
// scenario simulator (load_scenario, Simulator).

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "clearance/motion/base_controller.h"
#include "clearance/motion/dmp.h"
#include "clearance/motion/obstacle_term.h"
#include "clearance/simulation/scenario.h"
#include "clearance/simulation/simulator.h"

namespace clearance::python {
namespace {

const char* base_status_name(BaseControllerStatus status) {
  switch (status) {
    case BaseControllerStatus::kDriving:
      return "driving";
    case BaseControllerStatus::kTurning:
      return "turning";
    case BaseControllerStatus::kReached:
      return "reached";
    case BaseControllerStatus::kInvalidInput:
      return "invalid_input";
  }
  return "?";
}

BaseCommand to_command(const py::handle& object) {
  if (py::isinstance<BaseCommand>(object)) return object.cast<BaseCommand>();
  const Eigen::VectorXd v = to_vector(object, "command (linear, angular)");
  if (v.size() != 2) throw std::invalid_argument("command: expected (linear m/s, angular rad/s)");
  return BaseCommand{v[0], v[1]};
}

// The parameters with keyword overrides; an unknown keyword is a ValueError.
BaseControllerParameters base_parameters(const py::kwargs& kwargs) {
  BaseControllerParameters p;
  py::object object = py::cast(p, py::return_value_policy::reference);
  for (const auto& item : kwargs) {
    const std::string key = item.first.cast<std::string>();
    if (!py::hasattr(object, key.c_str()) || key.rfind("__", 0) == 0) {
      throw std::invalid_argument("BaseController: unknown parameter '" + key + "'");
    }
    object.attr(key.c_str()) = item.second;
  }
  return p;
}

py::object finite_or_inf(double value) { return py::float_(value); }

py::dict summary_dict(const SimulationSummary& s) {
  py::dict by_class;
  for (int c = 0; c < kNumPairClasses; ++c) {
    by_class[pair_class_name(static_cast<PairClass>(c))] = s.min_clearance_by_class[static_cast<std::size_t>(c)];
  }
  py::list arms;
  for (const ArmOutcome& arm : s.arms) {
    py::dict d;
    d["arm"] = arm.arm;
    d["hold"] = arm.hold;
    d["reached"] = arm.reached;
    d["final_error_m"] = arm.final_error_m;
    arms.append(d);
  }
  py::dict out;
  out["scenario"] = s.scenario;
  out["reached_goal"] = s.reached_goal;
  out["collided"] = s.collided;
  out["collision_time_s"] = s.collided ? py::object(py::float_(s.collision_time_s)) : py::object(py::none());
  out["collision_pair"] = s.collided ? py::object(py::str(s.collision_pair)) : py::object(py::none());
  out["final_error_m"] = s.final_error_m;
  out["base_position_error_m"] = s.base_position_error_m;
  out["base_angle_error_rad"] = s.base_angle_error_rad;
  out["min_clearance_m"] = finite_or_inf(s.min_clearance_m);
  out["min_clearance_by_class_m"] = by_class;
  out["steps"] = s.steps;
  out["simulated_s"] = s.simulated_s;
  py::dict monitor_us;
  monitor_us["mean"] = s.monitor_us_mean;
  monitor_us["max"] = s.monitor_us_max;
  py::dict controller_us;
  controller_us["mean"] = s.controller_us_mean;
  controller_us["max"] = s.controller_us_max;
  out["monitor_us"] = monitor_us;
  out["controller_us"] = controller_us;
  out["arms"] = arms;
  return out;
}

}  // namespace

void bind_motion(py::module_& m) {
  // --- DMP.
  py::class_<Dmp>(m, "Dmp",
                  "Discrete dynamic movement primitive, Hoffmann et al. ICRA 2009 eq. 6 (see "
                  "clearance/motion/dmp.h): tau v' = K (g - x) - D v - K (g - x0) s + K f(s) + p, tau x' = v, "
                  "tau s' = -alpha s. tau in s; x, x0, g in the caller's unit (m or rad).")
      .def(py::init([](int dimensions, double K, const py::object& D, double alpha, int basis_functions) {
             DmpParameters p;
             p.K = K;
             p.D = D.is_none() ? 2.0 * std::sqrt(K) : D.cast<double>();
             p.alpha = alpha;
             p.basis_functions = basis_functions;
             return Dmp(dimensions, p);
           }),
           py::arg("dimensions"), py::arg("K") = kDmpDefaultStiffness, py::arg("D") = py::none(),
           py::arg("alpha") = 4.0, py::arg("basis_functions") = 25,
           "D defaults to critical damping 2 sqrt(K). Raises ValueError naming the field.")
      .def(
          "learn",
          [](Dmp& dmp, const py::object& positions, double dt) {
            dmp.learn(to_matrix(positions, "positions", -1, dmp.dimensions()), dt);
          },
          py::arg("positions"), py::arg("dt"),
          "Learns the forcing term from a demonstration: positions (samples x dimensions), row k at time k dt "
          "(s). Sets x0, g, tau = (samples - 1) dt, then reset(x0, g).")
      .def(
          "reset",
          [](Dmp& dmp, const py::object& x0, const py::object& goal) {
            dmp.reset(to_vector(x0, "x0"), to_vector(goal, "goal"));
          },
          py::arg("x0"), py::arg("goal"), "Starts a new motion from x0 toward goal (weights and tau stay).")
      .def(
          "set_goal",
          [](Dmp& dmp, const py::object& goal) {
            if (!dmp.set_goal(to_vector(goal, "goal"))) {
              throw std::invalid_argument("Dmp.set_goal: goal must have " + std::to_string(dmp.dimensions()) +
                                          " finite values");
            }
          },
          py::arg("goal"), "Moves the goal during the motion. ValueError for a wrong size or non-finite value.")
      .def(
          "step",
          [](Dmp& dmp, double dt, const py::object& coupling) {
            const bool ok = coupling.is_none() ? dmp.step(dt) : dmp.step(dt, to_vector(coupling, "coupling"));
            if (!ok) {
              throw std::invalid_argument("Dmp.step: refused (dt must be > 0 and finite, coupling finite with " +
                                          std::to_string(dmp.dimensions()) +
                                          " values, and the step must not overflow); state unchanged");
            }
          },
          py::arg("dt"), py::arg("coupling") = py::none(),
          "One step of dt (s) with coupling p (unit of K (g - x); None = 0). ValueError for refused input.")
      .def_property_readonly(
          "position", [](const Dmp& d) { return Eigen::VectorXd(d.position()); }, "x")
      .def_property_readonly(
          "velocity", [](const Dmp& d) { return Eigen::VectorXd(d.velocity()); }, "x' = v / tau (unit of x per s)")
      .def_property_readonly(
          "scaled_velocity", [](const Dmp& d) { return Eigen::VectorXd(d.scaled_velocity()); },
          "v = tau x' (unit of x)")
      .def_property_readonly("phase", &Dmp::phase, "s in (0, 1]")
      .def_property_readonly("goal", [](const Dmp& d) { return Eigen::VectorXd(d.goal()); })
      .def_property_readonly("start", [](const Dmp& d) { return Eigen::VectorXd(d.start()); })
      .def_property("tau", &Dmp::tau, &Dmp::set_tau, "Temporal scale (s); setting it keeps x'.")
      .def_property_readonly(
          "weights", [](const Dmp& d) { return Eigen::MatrixXd(d.weights()); }, "basis_functions x dimensions")
      .def_property_readonly("centres", [](const Dmp& d) { return Eigen::VectorXd(d.centres()); })
      .def_property_readonly("widths", [](const Dmp& d) { return Eigen::VectorXd(d.widths()); })
      .def_property_readonly("dimensions", &Dmp::dimensions)
      .def(
          "forcing", [](const Dmp& d, double s) { return d.forcing(s); }, py::arg("s"), "f(s), one per dimension.")
      .def("converged", &Dmp::converged, py::arg("tolerance"), "|g - x| <= tolerance and |v| <= tolerance.");

  m.def(
      "obstacle_term",
      [](const py::object& x, const py::object& v, const py::object& o, double distance, double gamma, double beta,
         double influence_distance) {
        ObstacleTermParameters params;
        params.gamma = gamma;
        params.beta = beta;
        params.influence_distance = influence_distance;
        validate(params);
        return obstacle_term(to_vector3(x, "x"), to_vector3(v, "v"), to_vector3(o, "o"), distance, params);
      },
      py::arg("x"), py::arg("v"), py::arg("o"), py::arg("distance"), py::arg("gamma") = ObstacleTermParameters{}.gamma,
      py::arg("beta") = ObstacleTermParameters{}.beta,
      py::arg("influence_distance") = ObstacleTermParameters{}.influence_distance,
      "Hoffmann et al. 2009 eq. 7-8 coupling term p = g(d) gamma R v phi exp(-beta phi) for robot point x (m, "
      "W) moving at v (the Dmp's scaled velocity), obstacle closest point o (m, W) at signed distance "
      "`distance` (m); gated to 0 at influence_distance (m; <= 0 disables the gate).");
  m.def("obstacle_gate", &obstacle_gate, py::arg("distance"), py::arg("influence_distance"),
        "The gate g(d) in [0, 1] of obstacle_term.");

  // --- Base.
  py::class_<BaseCommand>(m, "BaseCommand", "Unicycle command: linear (m/s along the base's +x), angular (rad/s).")
      .def(py::init([](double linear, double angular) {
             return BaseCommand{linear, angular};
           }),
           py::arg("linear") = 0.0, py::arg("angular") = 0.0)
      .def_readwrite("linear", &BaseCommand::linear)
      .def_readwrite("angular", &BaseCommand::angular)
      .def("__iter__", [](const BaseCommand& c) { return py::iter(py::make_tuple(c.linear, c.angular)); })
      .def("__repr__", [](const BaseCommand& c) {
        return "BaseCommand(linear=" + std::to_string(c.linear) + ", angular=" + std::to_string(c.angular) + ")";
      });

  py::class_<BaseRepulsion>(m, "BaseRepulsion", "A base-obstacle pair as the base controller reads it (m, W).")
      .def(py::init(
               [](double distance, const py::object& p_W_base, const py::object& p_W_obstacle, const py::object& n) {
                 BaseRepulsion r;
                 r.distance = distance;
                 r.p_W_base = to_vector3(p_W_base, "p_W_base");
                 r.p_W_obstacle = to_vector3(p_W_obstacle, "p_W_obstacle");
                 r.n_W_base_to_obstacle = to_vector3(n, "n_W_base_to_obstacle");
                 return r;
               }),
           py::arg("distance"), py::arg("p_W_base"), py::arg("p_W_obstacle"), py::arg("n_W_base_to_obstacle"))
      .def_readonly("distance", &BaseRepulsion::distance)
      .def_property_readonly("p_W_base", [](const BaseRepulsion& r) { return Eigen::Vector3d(r.p_W_base); })
      .def_property_readonly("p_W_obstacle", [](const BaseRepulsion& r) { return Eigen::Vector3d(r.p_W_obstacle); })
      .def_property_readonly("n_W_base_to_obstacle",
                             [](const BaseRepulsion& r) { return Eigen::Vector3d(r.n_W_base_to_obstacle); });
  m.def(
      "base_repulsion", [](const PyMonitorPair& pair) { return base_repulsion(pair.to_cpp()); }, py::arg("pair"),
      "The repulsion input for a 'base_obstacle' MonitorPair (distance +inf if not found).");

  py::class_<BaseControllerParameters>(m, "BaseControllerParameters",
                                       "Gains and limits of BaseController (see clearance/motion/base_controller.h).")
      .def(py::init<>())
      .def_readwrite("attraction_gain", &BaseControllerParameters::attraction_gain, "1/s")
      .def_readwrite("repulsion_gain", &BaseControllerParameters::repulsion_gain, "m^4/s")
      .def_readwrite("influence_distance", &BaseControllerParameters::influence_distance, "m")
      .def_readwrite("heading_gain", &BaseControllerParameters::heading_gain, "1/s")
      .def_readwrite("max_linear_velocity", &BaseControllerParameters::max_linear_velocity, "m/s")
      .def_readwrite("max_angular_velocity", &BaseControllerParameters::max_angular_velocity, "rad/s")
      .def_readwrite("max_linear_acceleration", &BaseControllerParameters::max_linear_acceleration, "m/s^2")
      .def_readwrite("max_angular_acceleration", &BaseControllerParameters::max_angular_acceleration, "rad/s^2")
      .def_readwrite("position_tolerance", &BaseControllerParameters::position_tolerance, "m")
      .def_readwrite("angle_tolerance", &BaseControllerParameters::angle_tolerance, "rad")
      .def_readwrite("final_approach_distance", &BaseControllerParameters::final_approach_distance, "m")
      .def_readwrite("tangential_angle", &BaseControllerParameters::tangential_angle, "rad");

  py::class_<BaseController>(m, "BaseController",
                             "Potential-field controller of a differential-drive base (attraction to the goal "
                             "pose, Khatib repulsion, unicycle heading law, velocity and acceleration limits).")
      .def(py::init([](const py::kwargs& kwargs) { return BaseController(base_parameters(kwargs)); }),
           "Keyword arguments override BaseControllerParameters fields (e.g. max_linear_velocity=0.3). Raises "
           "ValueError naming the field.")
      .def(
          "reset", [](BaseController& c, const py::object& current) { c.reset(to_command(current)); },
          py::arg("current") = BaseCommand{}, "Sets the command executing now; phase back to driving forwards.")
      .def(
          "step",
          [](BaseController& c, const py::object& pose, const py::object& goal, const py::object& repulsions,
             double dt) {
            std::vector<BaseRepulsion> pushes;
            for (const auto& item : repulsions) {
              if (py::isinstance<PyMonitorPair>(item)) {
                pushes.push_back(base_repulsion(item.cast<PyMonitorPair>().to_cpp()));
              } else {
                pushes.push_back(item.cast<BaseRepulsion>());
              }
            }
            return c.step(to_base_pose(pose, "pose"), to_base_pose(goal, "goal"), pushes.data(),
                          static_cast<int>(pushes.size()), dt);
          },
          py::arg("pose"), py::arg("goal"), py::arg("repulsions") = py::list(), py::arg("dt"),
          "One control step from pose toward goal (BasePose or (x, y, yaw)); repulsions: BaseRepulsion or "
          "'base_obstacle' MonitorPair items; dt (s). Returns a BaseCommand; bad input gives (0, 0) and status "
          "'invalid_input'.")
      .def(
          "reached",
          [](const BaseController& c, const py::object& pose, const py::object& goal) {
            return c.reached(to_base_pose(pose, "pose"), to_base_pose(goal, "goal"));
          },
          py::arg("pose"), py::arg("goal"))
      .def_property_readonly(
          "status", [](const BaseController& c) { return base_status_name(c.status()); },
          "'driving', 'turning', 'reached' or 'invalid_input'")
      .def_property_readonly(
          "last_field", [](const BaseController& c) { return Eigen::Vector2d(c.last_field()); },
          "Desired planar velocity u (m/s, W) of the last step.")
      .def_property_readonly("driving_backwards", &BaseController::driving_backwards)
      .def_property_readonly("last_command", &BaseController::last_command)
      .def_property_readonly("parameters", &BaseController::parameters);

  m.def(
      "integrate_unicycle",
      [](const py::object& pose, const py::object& command, double dt) {
        return integrate_unicycle(to_base_pose(pose, "pose"), to_command(command), dt);
      },
      py::arg("pose"), py::arg("command"), py::arg("dt"),
      "Exact unicycle motion for dt (s) from pose (BasePose or (x, y, yaw)) under command (BaseCommand or "
      "(linear, angular)); yaw wrapped into (-pi, pi].");

  // --- Simulation.
  py::class_<Scenario>(m, "Scenario", "A simulation scenario read from YAML (robots/scenarios/README.md).")
      .def_readonly("file", &Scenario::file)
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("urdf", &Scenario::urdf)
      .def_readwrite("dt", &Scenario::dt, "s")
      .def_readwrite("duration", &Scenario::duration, "s")
      .def_readwrite("stop_on_collision", &Scenario::stop_on_collision)
      .def_property_readonly("arms",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const ArmGoalSpec& arm : s.arms) names.push_back(arm.arm);
                               return names;
                             })
      .def_property_readonly("obstacles",
                             [](const Scenario& s) {
                               py::list out;
                               for (const ObstacleSpec& o : s.obstacles) {
                                 py::dict d;
                                 d["name"] = o.name;
                                 d["shape"] = o.shape_W;
                                 d["moving"] = !o.path.empty();
                                 out.append(d);
                               }
                               return out;
                             })
      .def("__repr__", [](const Scenario& s) { return "Scenario('" + s.name + "')"; });
  m.def("load_scenario", &load_scenario, py::arg("path"),
        "Reads a scenario YAML file. Raises ValueError naming the file and field.");

  py::class_<Simulator>(m, "Simulator",
                        "Fixed-step kinematic simulation of a scenario (monitor, base controller, DMPs and arm "
                        "controllers). A distance below zero is a collision.")
      .def(py::init([](const py::object& scenario) {
             if (py::isinstance<py::str>(scenario))
               return std::make_unique<Simulator>(load_scenario(scenario.cast<std::string>()));
             return std::make_unique<Simulator>(scenario.cast<const Scenario&>());
           }),
           py::arg("scenario"), "scenario: a Scenario or a path to its YAML file.")
      .def(
          "run",
          [](Simulator& sim) {
            SimulationSummary summary;
            {
              py::gil_scoped_release release;
              summary = sim.run();
            }
            return summary_dict(summary);
          },
          "Steps to the end (without the GIL) and returns the summary as a dict: reached_goal, collided, "
          "collision_time_s, collision_pair, final_error_m, base errors, min_clearance_m, "
          "min_clearance_by_class_m (+inf where a class has no pair), steps, simulated_s, timings, arms.")
      .def("step", &Simulator::step, "One step; False once the run has ended.")
      .def("summary", [](const Simulator& sim) { return summary_dict(sim.summary()); })
      .def_property_readonly("time", &Simulator::time, "s")
      .def(
          "trajectory",
          [](const Simulator& sim) {
            const auto& columns = sim.columns();
            const auto& log = sim.log();
            const auto n_cols = static_cast<py::ssize_t>(columns.size());
            const auto rows = static_cast<py::ssize_t>(sim.rows());
            py::dict out;
            for (py::ssize_t c = 0; c < n_cols; ++c) {
              py::array_t<double> column(rows);
              double* data = column.mutable_data();
              for (py::ssize_t r = 0; r < rows; ++r) data[r] = log[static_cast<std::size_t>(r * n_cols + c)];
              out[py::str(columns[static_cast<std::size_t>(c)])] = column;
            }
            return out;
          },
          "The log so far as {column name: (rows,) array}, the columns of trajectory.csv.");
}

}  // namespace clearance::python
