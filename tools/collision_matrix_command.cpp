// Placeholder while the command is written.
#include <CLI/CLI.hpp>

#include "commands.h"

namespace clearance::tools {

void add_collision_matrix_command(CLI::App& app, int& exit_code) {
  (void)app;
  (void)exit_code;
}

}  // namespace clearance::tools
