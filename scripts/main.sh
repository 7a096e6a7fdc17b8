#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the validation and the
# timing report, and prints where the reports are.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
bin="${BUILD_DIR:-$root/build}/bin"
reports="$root/reports"
mkdir -p "$reports"
"$bin/clearance" validate --pairs "${PAIRS:-1000000}" --seed 1 \
  --json "$reports/validation.json" --markdown "$reports/validation.md"
"$bin/clearance" bench --json "$reports/bench.json" --markdown "$reports/bench.md" --plots "$reports"
"$bin/clearance" simulate "$root/robots/scenarios/mobile_manipulator.yaml" --out "$reports/simulation"
echo "Reports: $reports/validation.md, $reports/bench.md, $reports/kernel_bench.png, $reports/monitor_loop.png"
echo "Simulation of the mobile manipulator: $reports/simulation/summary.json, trajectory.csv and path.png, clearance.png, potential.png, velocity.png"
