// `clearance simulate SCENARIO --out DIR`: runs a scenario (simulation/
// simulator.h) and writes trajectory.csv, summary.json and the plots.
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_support.h"
#include "clearance/simulation/simulator.h"
#include "commands.h"
#include "data_paths.h"
#include "scene_page.h"

namespace clearance::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SimulateArgs {
  std::string scenario;
  std::string out_dir;
  std::string python = "/usr/bin/python3";
  bool no_plots = false;
  bool quiet = false;
};

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json shape_json(const Shape& shape) {
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    return {{"type", "sphere"}, {"center", {s->p_WC.x(), s->p_WC.y(), s->p_WC.z()}}, {"radius", s->radius}};
  }
  if (const auto* c = std::get_if<Capsule>(&shape)) {
    return {{"type", "capsule"},
            {"p", {c->p_WP.x(), c->p_WP.y(), c->p_WP.z()}},
            {"q", {c->p_WQ.x(), c->p_WQ.y(), c->p_WQ.z()}},
            {"radius", c->radius}};
  }
  if (const auto* b = std::get_if<Box>(&shape)) {
    json rotation = json::array();
    for (int r = 0; r < 3; ++r) rotation.push_back({b->X_WB(r, 0), b->X_WB(r, 1), b->X_WB(r, 2)});
    const Eigen::Vector3d t = b->X_WB.translation();
    return {{"type", "box"},
            {"center", {t.x(), t.y(), t.z()}},
            {"rotation", rotation},
            {"half_extents", {b->half_extents.x(), b->half_extents.y(), b->half_extents.z()}}};
  }
  const auto& h = std::get<Halfspace>(shape);
  return {{"type", "halfspace"}, {"normal", {h.n_W.x(), h.n_W.y(), h.n_W.z()}}, {"offset", h.offset}};
}

json summary_json(const Simulator& sim, const SimulationSummary& s) {
  const Scenario& sc = sim.scenario();
  json by_class = json::object();
  for (int c = 0; c < kNumPairClasses; ++c) {
    by_class[pair_class_name(static_cast<PairClass>(c))] =
        number_or_null(s.min_clearance_by_class[static_cast<std::size_t>(c)]);
  }
  json arms = json::array();
  for (std::size_t i = 0; i < s.arms.size(); ++i) {
    const ArmGoalSpec& spec = sc.arms[i];
    arms.push_back({{"arm", s.arms[i].arm},
                    {"hold", s.arms[i].hold},
                    {"reached", s.arms[i].reached},
                    {"final_error_m", s.arms[i].final_error_m},
                    {"goal", {spec.goal.x(), spec.goal.y(), spec.goal.z()}},
                    {"goal_frame", spec.goal_in_base_frame ? "base" : "world"},
                    {"gamma", spec.obstacle_term.gamma}});
  }
  json obstacles = json::array();
  for (const ObstacleSpec& o : sc.obstacles) {
    json j = {{"name", o.name}, {"shape", shape_json(o.shape_W)}, {"moving", !o.path.empty()}};
    obstacles.push_back(j);
  }
  json out = {{"scenario", s.scenario},
              {"file", sc.file},
              {"description", sc.description},
              {"reached_goal", s.reached_goal},
              {"collided", s.collided},
              {"collision_time_s", s.collided ? json(s.collision_time_s) : json(nullptr)},
              {"collision_pair", s.collided ? json(s.collision_pair) : json(nullptr)},
              {"final_error_m", s.final_error_m},
              {"min_clearance_m", number_or_null(s.min_clearance_m)},
              {"min_clearance_by_class_m", by_class},
              {"steps", s.steps},
              {"near_pairs_truncated_steps", s.near_pairs_truncated_steps},
              {"simulated_s", s.simulated_s},
              {"dt_s", sc.dt},
              {"monitor_us", {{"mean", s.monitor_us_mean}, {"max", s.monitor_us_max}}},
              {"controller_us", {{"mean", s.controller_us_mean}, {"max", s.controller_us_max}}},
              {"arms", arms},
              {"obstacles", obstacles},
              {"tolerances",
               {{"arm_m", sc.arm_tolerance},
                {"base_position_m", sc.base_position_tolerance},
                {"base_angle_rad", sc.base_angle_tolerance}}}};
  if (sc.sensor.enabled) {
    out["sensor"] = {{"type", sc.sensor.lidar ? "lidar" : "camera"},
                     {"link", sc.sensor.link},
                     {"frames", s.sensor_frames},
                     {"rate_hz", sc.sensor.rate},
                     {"min_perceived_clearance_m", number_or_null(s.min_perceived_clearance_m)}};
  }
  if (!sc.obstacle_files.empty()) {
    json files = json::array();
    for (const ObstacleFileSpec& f : sc.obstacle_files) {
      files.push_back({{"name", f.name}, {"file", f.file}, {"kind", f.octomap ? "octomap" : "point_cloud"}});
    }
    out["obstacle_files"] = files;
  }
  if (sc.base.enabled) {
    out["base"] = {{"goal", {sc.base.goal.x, sc.base.goal.y, sc.base.goal.yaw}},
                   {"position_error_m", s.base_position_error_m},
                   {"angle_error_rad", s.base_angle_error_rad}};
  }
  return out;
}

void write_csv(const Simulator& sim, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  const auto& cols = sim.columns();
  for (std::size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
  out << "\n" << std::setprecision(9);
  const auto& log = sim.log();
  for (int r = 0; r < sim.rows(); ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double v = log[static_cast<std::size_t>(r) * cols.size() + c];
      out << (c ? "," : "");
      if (std::isfinite(v)) out << v;  // empty for a class without pairs
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error("failed writing " + path);
}

// The sensor scans kept for the plots: one row per point, t (s) and x, y, z
// (m, world frame).
void write_cloud_csv(const Simulator& sim, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "t,x,y,z\n" << std::setprecision(9);
  for (const SensorFrame& f : sim.sensor_frames()) {
    for (const Eigen::Vector3d& p : f.points_W) out << f.t << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  if (!out) throw std::runtime_error("failed writing " + path);
}

void show_progress(double t, double clearance, void* context) {
  const double duration = *static_cast<const double*>(context);
  std::cerr << "\r[simulate] t = " << std::fixed << std::setprecision(2) << t << " / " << duration
            << " s   min clearance " << std::setprecision(4) << clearance << " m   " << std::flush;
}

int run(const SimulateArgs& args) {
  const Scenario scenario = load_scenario(args.scenario);
  Simulator sim(scenario);
  double duration = scenario.duration;
  const SimulationSummary s = args.quiet ? sim.run() : sim.run(show_progress, &duration);
  if (!args.quiet) std::cerr << "\n";

  std::error_code ec;
  fs::create_directories(args.out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + args.out_dir + ": " + ec.message());
  const std::string csv = (fs::path(args.out_dir) / "trajectory.csv").string();
  const std::string summary = (fs::path(args.out_dir) / "summary.json").string();
  write_csv(sim, csv);
  if (scenario.sensor.enabled) write_cloud_csv(sim, (fs::path(args.out_dir) / "cloud.csv").string());
  const json summary_content = summary_json(sim, s);
  write_file(summary, summary_content.dump(2) + "\n");
  // The browser page (web/): the log replayed through a monitor, in one file.
  const std::string page = (fs::path(args.out_dir) / "scene.html").string();
  bool page_written = false;
  if (viewer::bundle_available()) {
    viewer::SimulationPageOptions page_options;
    page_options.sensor_frames = sim.sensor_frames();
    viewer::write_page(page, viewer::simulation_page(sim.scenario(), viewer::TrajectoryLog{sim.columns(), sim.log()},
                                                     summary_content, page_options));
    page_written = true;
  } else {
    std::cerr << "clearance simulate: no scene.html: this clearance was built without the viewer's script\n";
  }

  std::cout << "scenario " << s.scenario << ": " << (s.reached_goal ? "reached its goals" : "did not reach its goals")
            << ", " << (s.collided ? "collided (" + s.collision_pair + ")" : "no collision") << ", min clearance "
            << s.min_clearance_m << " m, final error " << s.final_error_m << " m, " << s.steps << " steps\n";
  int status = 0;
  if (!args.no_plots) {
    const fs::path script = tool_script("plot_simulation.py");
    if (const auto failure = run_program({args.python, script.string(), summary, csv, args.out_dir})) {
      std::cerr << "clearance simulate: plotting failed: " << *failure << " (needs matplotlib for " << args.python
                << ")\n";
      status = 1;
    }
  }
  std::cout << "wrote " << csv << ", " << summary;
  if (!args.no_plots && status == 0) std::cout << " and the plots path.png, clearance.png, potential.png, velocity.png";
  std::cout << " in " << args.out_dir << "\n";
  if (page_written) std::cout << "open " << page << " in a browser: the run in 3-D, its timeline and clearance plot\n";
  return status;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run a scenario: arms, base and obstacles around the monitor");
  cmd->add_option("scenario", args->scenario, "Scenario YAML (robots/scenarios/*.yaml)")->required();
  cmd->add_option("--out", args->out_dir, "Folder for trajectory.csv, summary.json and the plots (created)")
      ->required();
  cmd->add_option("--python", args->python, "Python with matplotlib for the plots");
  cmd->add_flag("--no-plots", args->no_plots, "Write the CSV and JSON only");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
