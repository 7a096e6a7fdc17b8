// `clearance validate`: our kernels against the exact reference, FCL, libccd and Bullet.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "clearance/validation/validation_runner.h"
#include "commands.h"

namespace clearance::tools {
namespace {

struct ValidateArgs {
  validation::ValidationOptions options;
  std::string json_path;
  std::string markdown_path;
  std::vector<std::string> types;
  std::string replay;
  bool no_fcl = false;
  bool no_ccd = false;
  bool no_bullet = false;
};

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
  if (!out) throw std::runtime_error("failed writing " + path);
}

int run(ValidateArgs& args) {
  if (!args.replay.empty()) {
    const auto colon = args.replay.rfind(':');
    if (colon == std::string::npos)
      throw std::invalid_argument("--replay expects TYPE:INDEX, got '" + args.replay + "'");
    const auto type = validation::parse_pair_type(args.replay.substr(0, colon));
    const std::uint64_t index = std::stoull(args.replay.substr(colon + 1));
    std::cout << validation::replay_pair(type, args.options.seed, index);
    return 0;
  }
  if (!args.types.empty()) {
    args.options.types.clear();
    for (const auto& t : args.types) args.options.types.push_back(validation::parse_pair_type(t));
  }
  args.options.run_fcl = !args.no_fcl;
  args.options.run_ccd = !args.no_ccd;
  args.options.run_bullet = !args.no_bullet;
  const auto report =
      validation::run_validation(args.options, [](validation::PairType type, const char* what, double fraction) {
        std::fprintf(stderr, "\r%-18s %-28s %5.1f%%", validation::pair_type_name(type), what, 100.0 * fraction);
        if (fraction >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
      });
  const std::string markdown = validation::to_markdown(report);
  if (!args.json_path.empty()) write_file(args.json_path, validation::to_json(report).dump(2) + "\n");
  if (!args.markdown_path.empty()) write_file(args.markdown_path, markdown);
  std::cout << markdown;
  if (!report.clearance_within_tolerance()) {
    std::cerr << "clearance validate: our kernels are off the reference by more than " << args.options.tolerance_m
              << " m\n";
    return 2;
  }
  return 0;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd =
      app.add_subcommand("validate", "Compare the kernels with the exact reference, FCL, libccd and Bullet");
  cmd->add_option("--pairs", args->options.pairs_per_type, "Pairs per pair type")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->options.seed, "Generator seed");
  cmd->add_option("--engine-pairs", args->options.engine_pairs_per_type,
                  "Pairs per type also run through FCL, libccd and Bullet (the first ones)");
  cmd->add_option("--fcl-timeout", args->options.fcl_timeout_s,
                  "Seconds FCL may take on one pair before it counts as a stall")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--workers", args->options.workers, "Threads and FCL child processes")->check(CLI::Range(1, 64));
  cmd->add_option("--type", args->types, "Only these pair types (e.g. capsule-box); repeatable");
  cmd->add_option("--json", args->json_path, "Write the JSON report here");
  cmd->add_option("--markdown", args->markdown_path, "Write the Markdown report here");
  cmd->add_option("--replay", args->replay, "Print one case, TYPE:INDEX, with every engine's answer");
  cmd->add_flag("--no-fcl", args->no_fcl, "Skip FCL");
  cmd->add_flag("--no-ccd", args->no_ccd, "Skip libccd");
  cmd->add_flag("--no-bullet", args->no_bullet, "Skip Bullet");
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace clearance::tools
