#!/usr/bin/env bash
# Checks that clearance is usable from other projects: builds clearance into
# BUILD_DIR (default: build; an existing build is reused and brought up to
# date), builds the API reference (the `docs` target: any Doxygen warning
# fails), installs into a temporary prefix, then builds and runs
# examples/consumer against it with find_package(clearance), and compiles,
# links and runs examples/consumer/pkg_config_check.cpp with nothing but
# `pkg-config --cflags --libs clearance`, and imports the installed Python
# package (PYTHONPATH=PREFIX/lib/python3/dist-packages) and writes a viewer
# page with it and with the installed program. Any failure stops with a message.
# KEEP_PREFIX=1 keeps the temporary prefix and prints where it is.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${BUILD_DIR:-$root/build}"
jobs="$(nproc)"

fail() {
  echo "consumer.sh: FAILED: $*" >&2
  exit 1
}
step() { echo "consumer.sh: $*"; }

"$root/scripts/install-deps.sh"

if [ -f "$build_dir/CMakeCache.txt" ]; then
  step "reusing $build_dir"
  cmake "$build_dir" >/dev/null || fail "re-configuring $build_dir"
else
  step "configuring $build_dir"
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null \
    || fail "configuring clearance in $build_dir"
fi
cmake --build "$build_dir" -j"$jobs" || fail "building clearance in $build_dir"

step "API reference (Doxygen; any warning fails)"
command -v doxygen >/dev/null || fail "doxygen is not installed (scripts/install-deps.sh installs it)"
cmake --build "$build_dir" --target docs || fail "the docs target (Doxygen warnings above)"
[ -f "$build_dir/docs/html/index.html" ] || fail "the docs target wrote no $build_dir/docs/html/index.html"

work="$(mktemp -d "${TMPDIR:-/tmp}/clearance-consumer.XXXXXX")"
if [ "${KEEP_PREFIX:-0}" = 1 ]; then
  trap 'echo "consumer.sh: kept $work"' EXIT
else
  trap 'rm -rf "$work"' EXIT
fi
prefix="$work/prefix"

step "installing into $prefix"
cmake --install "$build_dir" --prefix "$prefix" >/dev/null || fail "cmake --install into $prefix"
for f in bin/clearance include/clearance/version.h include/clearance/monitor/monitor.h \
  include/clearance/adapters/fcl_adapter.h include/clearance/adapters/ccd_adapter.h \
  share/clearance/robots/mobile_manipulator.urdf share/clearance/tools/plot_simulation.py; do
  [ -f "$prefix/$f" ] || fail "the install lacks $f"
done
config_dir="$(dirname "$(find "$prefix" -name clearanceConfig.cmake -print -quit)")"
[ -f "$config_dir/clearanceConfigVersion.cmake" ] || fail "the install lacks clearanceConfig.cmake or its version file"
pc_dir="$(dirname "$(find "$prefix" -name clearance.pc -print -quit)")"
[ -f "$pc_dir/clearance.pc" ] || fail "the install lacks clearance.pc"

step "find_package(clearance): examples/consumer"
cmake -S "$root/examples/consumer" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release || fail "configuring examples/consumer against $prefix"
cmake --build "$work/consumer-build" -j"$jobs" || fail "building examples/consumer"
"$work/consumer-build/consumer" || fail "examples/consumer exited with status $?"

step "pkg-config: examples/consumer/pkg_config_check.cpp"
export PKG_CONFIG_PATH="$pc_dir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
pkg-config --exists --print-errors clearance || fail "pkg-config cannot use clearance.pc"
[ "$(pkg-config --modversion clearance)" = "$(sed -n 's/^#define CLEARANCE_VERSION_STRING "\(.*\)"$/\1/p' "$prefix/include/clearance/version.h")" ] \
  || fail "clearance.pc's version differs from clearance/version.h"
# shellcheck disable=SC2046  # pkg-config's output is a list of words
c++ -std=c++17 -O2 -Wall -Wextra -Wpedantic "$root/examples/consumer/pkg_config_check.cpp" \
  $(pkg-config --cflags --libs clearance) -o "$work/pkg_config_check" \
  || fail "compiling or linking with pkg-config --cflags --libs clearance"
"$work/pkg_config_check" "$(pkg-config --variable=robotsdir clearance)" \
  || fail "pkg_config_check exited with status $?"

step "the installed program finds its data: clearance simulate"
"$prefix/bin/clearance" simulate "$prefix/share/clearance/robots/scenarios/single_arm_obstacles.yaml" \
  --out "$work/simulation" --quiet >/dev/null || fail "installed clearance simulate"
for f in summary.json trajectory.csv path.png scene.html; do
  [ -f "$work/simulation/$f" ] || fail "installed clearance simulate wrote no $f"
done

step "the installed program writes the viewer's pages: clearance view"
"$prefix/bin/clearance" view "$prefix/share/clearance/robots/mobile_manipulator.urdf" --out "$work/robot.html" \
  >/dev/null || fail "installed clearance view"
[ -s "$work/simulation/scene.html" ] || fail "installed clearance simulate wrote no scene.html"
grep -q 'id="clearance-scene"' "$work/robot.html" || fail "installed clearance view wrote no scene into robot.html"

step "the installed Python package: import clearance from $prefix/lib/python3/dist-packages"
python="${PYTHON:-/usr/bin/python3}"
PYTHONPATH="$prefix/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 "$python" - "$prefix" "$work" <<'PY' \
  || fail "import clearance from the installed prefix"
import os, sys
prefix, work = sys.argv[1], sys.argv[2]
import clearance
where = os.path.realpath(clearance.__file__)
assert where.startswith(os.path.realpath(prefix)), f"clearance imported from {where}, not from {prefix}"
d = clearance.signed_distance(clearance.Sphere([0, 0, 0], 1.0), clearance.Sphere([3, 0, 0], 0.5))
assert abs(d.distance - 1.5) < 1e-12, d.distance
page = clearance.view(os.path.join(prefix, "share/clearance/robots/mobile_manipulator.urdf"),
                      os.path.join(work, "python_robot.html"))
assert os.path.getsize(page) > 0
print("consumer.sh: import clearance OK from", os.path.dirname(where))
PY

step "OK: install, find_package, pkg-config, the Python package and docs ($build_dir/docs/html/index.html)"
