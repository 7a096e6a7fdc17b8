#include "data_paths.h"

#include <system_error>

namespace clearance::tools {

#ifndef CLEARANCE_SOURCE_DIR
#define CLEARANCE_SOURCE_DIR ""
#endif
#ifndef CLEARANCE_TOOLS_FROM_BIN
#define CLEARANCE_TOOLS_FROM_BIN "../share/clearance/tools"
#endif

namespace fs = std::filesystem;

fs::path tool_script(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed =
      ec ? fs::path() : (self.parent_path() / CLEARANCE_TOOLS_FROM_BIN / name).lexically_normal();
  if (!installed.empty() && fs::is_regular_file(installed, ec)) return installed;
  const std::string source_dir = CLEARANCE_SOURCE_DIR;
  if (!source_dir.empty()) {
    const fs::path in_source = fs::path(source_dir) / "tools" / name;
    if (fs::is_regular_file(in_source, ec) || installed.empty()) return in_source;
  }
  return installed.empty() ? fs::path(name) : installed;
}

}  // namespace clearance::tools
