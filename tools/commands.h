#pragma once
// Sub-commands of the `clearance` program; each registers its options and
// sets a callback on the CLI11 app.

namespace CLI {
class App;
}

namespace clearance::tools {

/// `clearance validate`: kernels vs the exact reference, FCL and libccd.
void add_validate_command(CLI::App& app, int& exit_code);
/// `clearance bench`: runs kernel_bench and writes the timing report and chart.
void add_bench_command(CLI::App& app, int& exit_code);
/// `clearance simulate`: runs a scenario and writes its trajectory, summary and plots.
void add_simulate_command(CLI::App& app, int& exit_code);
/// `clearance inspect`: links, joints, fitted collision shapes and checked pairs of a URDF.
void add_inspect_command(CLI::App& app, int& exit_code);
/// `clearance collision-matrix`: samples configurations and writes an SRDF of disabled pairs.
void add_collision_matrix_command(CLI::App& app, int& exit_code);
/// `clearance check-fit`: the fitted primitives against the real meshes in FCL on random configurations.
void add_check_fit_command(CLI::App& app, int& exit_code);
/// `clearance view`: a self-contained HTML page for a robot or a simulation run.
void add_view_command(CLI::App& app, int& exit_code);

}  // namespace clearance::tools
