// Scenario loading (yaml-cpp behind load_scenario), then a few simulator
// steps on what loaded.
//
// Input: scenario YAML. Every "ROBOTS_DIR" in it is replaced by a scratch
// folder holding copies of the project's robots (gen3.urdf, dual_arm_box.urdf,
// mobile_manipulator.urdf with its SRDF, copied from CLEARANCE_ROBOTS_DIR once
// per process; its wheel mesh is fuzz/data/tetra.stl), as in tests/data/fuzz-findings'
// scen_*.yaml, so every input names one of these fixed robots or a file that
// does not exist. Any std::exception is a clean rejection. A scenario that
// loads must run: the simulator is built and stepped kSteps times; a NaN in
// its summary's clearances is a finding.

#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

#include "clearance/simulation/scenario.h"
#include "clearance/simulation/simulator.h"
#include "fuzz_support.h"

namespace {

namespace fs = std::filesystem;
using clearance::fuzz::finding;

constexpr int kSteps = 25;

const std::string& robots_dir() {
  static const std::string dir = [] {
    const fs::path from = CLEARANCE_ROBOTS_DIR;
    const fs::path to = clearance::fuzz::scratch_dir() / "robots";
    fs::create_directories(to / "meshes");
    for (const char* name : {"gen3.urdf", "dual_arm_box.urdf", "mobile_manipulator.urdf", "mobile_manipulator.srdf"}) {
      fs::copy_file(from / name, to / name, fs::copy_options::overwrite_existing);
    }
    // The wheels: fuzz/data's tetrahedron, not the 113 KiB wheel, whose fit
    // takes ~10 s per input under the fuzz build's instrumentation.
    fs::copy_file(fs::path(CLEARANCE_PROJECT_DIR) / "fuzz/data/tetra.stl", to / "meshes/wheel.stl",
                  fs::copy_options::overwrite_existing);
    return to.string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  const std::string placeholder = "ROBOTS_DIR";
  for (std::size_t at = text.find(placeholder); at != std::string::npos;
       at = text.find(placeholder, at + robots_dir().size())) {
    text.replace(at, placeholder.size(), robots_dir());
  }
  const std::string path = clearance::fuzz::write_scratch("scenario.yaml", text);
  try {
    const clearance::Scenario scenario = clearance::load_scenario(path);
    clearance::Simulator simulator(scenario);
    for (int i = 0; i < kSteps && simulator.step(); ++i) {
    }
    const clearance::SimulationSummary summary = simulator.summary();
    if (std::isnan(summary.min_clearance_m)) finding("simulator summary: min_clearance_m is NaN");
    for (double d : summary.min_clearance_by_class) {
      if (std::isnan(d)) finding("simulator summary: a class minimum is NaN");
    }
  } catch (const std::exception& e) {
    clearance::fuzz::rejected(e);
  }
  return 0;
}
