#pragma once
// Where the `clearance` program finds the files it ships with.

#include <filesystem>
#include <string>

namespace clearance::tools {

/// The plotting script `name` (e.g. "plot_bench.py"): first next to the
/// installed program, <folder of /proc/self/exe>/CLEARANCE_TOOLS_FROM_BIN
/// (../share/clearance/tools), else in the source tree the program was built
/// from, CLEARANCE_SOURCE_DIR/tools. When neither exists, the installed
/// path, for the caller's error message.
std::filesystem::path tool_script(const std::string& name);

}  // namespace clearance::tools
