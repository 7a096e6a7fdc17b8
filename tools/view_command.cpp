// `clearance view`: writes one self-contained HTML page (web/cpp/scene_page.h)
// for a robot (URDF) or for a run directory of `clearance simulate`.
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "robot_args.h"
#include "scene_page.h"

namespace clearance::tools {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  RobotArgs robot;
  std::string q;
  std::string scenario;
  std::string out;
  int samples = 17;
  long max_mesh_triangles = viewer::kDefaultMaxMeshTriangles;
  int max_frames = 400;
};

/// "0.1 0.2, -0.3": numbers separated by spaces or commas.
Eigen::VectorXd parse_q(const std::string& text) {
  std::string spaced = text;
  for (char& c : spaced) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(spaced);
  std::vector<double> values;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw std::invalid_argument("--q: '" + word + "' is not a finite number");
    }
    values.push_back(v);
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

int run(const ViewArgs& args) {
  std::error_code ec;
  std::string html;
  if (fs::is_directory(args.robot.urdf, ec)) {
    viewer::SimulationPageOptions options;
    options.max_frames = args.max_frames;
    options.max_mesh_triangles = args.max_mesh_triangles;
    html = viewer::run_directory_page(args.robot.urdf, args.scenario, options);
  } else {
    const LoadedRobot robot = load_robot(args.robot);
    viewer::RobotPageOptions options;
    options.urdf_path = args.robot.urdf;
    options.package_paths = args.robot.package_paths;
    options.samples_per_joint = args.samples;
    options.max_mesh_triangles = args.max_mesh_triangles;
    if (!args.q.empty()) options.q = parse_q(args.q);
    html = viewer::robot_page(robot.model, robot.monitor_options, options);
  }
  viewer::write_page(args.out, html);
  std::cout << "wrote " << args.out << " (" << html.size() / 1024 << " KiB; open it in a browser, no server needed)\n";
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Write one self-contained HTML page (three.js, works from file://) for a robot or a simulation run");
  add_robot_options(*cmd, args->robot);
  // The positional option is a URDF or a run directory of `clearance simulate`.
  cmd->get_option("urdf")->description("Robot description (URDF), or a run directory written by `clearance simulate`");
  cmd->add_option("--out", args->out, "The page to write (robot.html, scene.html)")->required();
  cmd->add_option("--q", args->q,
                  "Robot: the configuration shown first, one value per movable joint in model order (rad or m; "
                  "spaces or commas; default: home)");
  cmd->add_option("--samples", args->samples, "Robot: values each joint slider offers (at least 2)")
      ->check(CLI::Range(2, 1000));
  cmd->add_option("--scenario", args->scenario, "Run directory: the scenario (default: the file summary.json names)");
  cmd->add_option("--max-frames", args->max_frames, "Run directory: most time steps the page holds")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--max-mesh-triangles", args->max_mesh_triangles,
                  "Most collision-mesh triangles the page embeds; meshes past it are left out with a note")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
