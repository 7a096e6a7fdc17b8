// The clearance command-line program.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"clearance: exact signed distance for robot collision monitoring"};
  app.require_subcommand(1);
  int exit_code = 0;
  clearance::tools::add_validate_command(app, exit_code);
  clearance::tools::add_bench_command(app, exit_code);
  clearance::tools::add_inspect_command(app, exit_code);
  clearance::tools::add_simulate_command(app, exit_code);
  clearance::tools::add_collision_matrix_command(app, exit_code);
  clearance::tools::add_check_fit_command(app, exit_code);
  clearance::tools::add_view_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "clearance: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
