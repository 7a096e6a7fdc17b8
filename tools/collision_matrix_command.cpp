// `clearance collision-matrix`: samples random configurations within the
// joint limits and writes an SRDF disabling the pairs that need no checking
// (adjacent, colliding at home, always or never colliding), as MoveIt's
// Setup Assistant does; merged with an input SRDF when one is given.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "clearance/robot/collision_matrix.h"
#include "commands.h"
#include "progress_bar.h"
#include "robot_args.h"

namespace clearance::tools {
namespace {

struct CollisionMatrixArgs {
  RobotArgs robot;
  std::string out;
  int samples = 10000;
  std::uint64_t seed = 1;
  double always_fraction = 0.95;
  double never_margin = 0.0;
  bool quiet = false;
};

void on_progress(int done, int, void* context) { static_cast<ProgressBar*>(context)->update(done); }

int run(const CollisionMatrixArgs& args) {
  try {
    const LoadedRobot robot = load_robot(args.robot);
    ProgressBar bar("sampling " + std::to_string(args.samples) + " configurations", args.samples, args.quiet);
    CollisionMatrixOptions options;
    options.samples = args.samples;
    options.seed = args.seed;
    options.always_fraction = args.always_fraction;
    options.never_margin = args.never_margin;
    options.progress = on_progress;
    options.progress_context = &bar;
    const auto start = std::chrono::steady_clock::now();
    const CollisionMatrix matrix = compute_collision_matrix(robot.model, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    bar.finish();
    write_collision_matrix_srdf(args.out, robot.model, matrix, args.robot.srdf);
    std::printf(
        "robot '%s': %zu link pairs with geometry considered, %d samples in %.2f s (seed %llu)\n"
        "disabled: Adjacent %d, Default %d, Always %d, Never %d; left to check: %d\n"
        "wrote %s%s\n",
        robot.model.name().c_str(), matrix.pairs.size(), matrix.samples, seconds,
        static_cast<unsigned long long>(args.seed), matrix.count(DisableReason::kAdjacent),
        matrix.count(DisableReason::kDefault), matrix.count(DisableReason::kAlways),
        matrix.count(DisableReason::kNever), matrix.enabled(), args.out.c_str(),
        args.robot.srdf.empty() ? "" : (" (merged with " + args.robot.srdf + ")").c_str());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::cerr << "clearance collision-matrix: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_collision_matrix_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CollisionMatrixArgs>();
  CLI::App* cmd = app.add_subcommand(
      "collision-matrix", "Sample configurations and write an SRDF of the pairs that need no checking");
  add_robot_options(*cmd, args->robot);
  cmd->add_option("--out", args->out, "SRDF to write")->required();
  cmd->add_option("--samples", args->samples, "Random configurations to sample")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the sampler (same seed, same SRDF)")->capture_default_str();
  cmd->add_option("--always-fraction", args->always_fraction,
                  "Share of samples a pair must collide in to be disabled as Always")
      ->capture_default_str();
  cmd->add_option("--never-margin", args->never_margin,
                  "A pair never closer than this (m) in any sample is disabled as Never")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
