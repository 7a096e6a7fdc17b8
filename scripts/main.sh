#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs a validation of every
# pair type and state, the timing report, the default simulation with its
# browser page and a screenshot of it, and prints where everything is.
#
#   ./scripts/main.sh          a few minutes on 2 cores (README states the time):
#                              2,000 pairs per type (200 through the other
#                              engines), benchmarks at 0.02 s per case
#   ./scripts/main.sh --full   the full campaign: 1,000,000 pairs per type and
#                              the benchmarks at their default times
# PAIRS, ENGINE_PAIRS and MIN_TIME override the sizes; BUILD_DIR the build
# folder (default build), REPORTS_DIR where the reports go (default reports).
#
# Each long step shows a progress bar (from the step's own percentages or
# simulated time, else the elapsed time) redrawn in place on a terminal, and
# a line every 30 s otherwise (a CI log). Each step's output goes to
# reports/logs/<step>.log; a failing step prints its tail and stops the job.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

full=0
for arg in "$@"; do
  case "$arg" in
    --full) full=1 ;;
    -h | --help)
      sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "main.sh: unknown argument '$arg' (--full or --help)" >&2
      exit 2
      ;;
  esac
done
if [ "$full" = 1 ]; then
  pairs="${PAIRS:-1000000}"
  engine_pairs="${ENGINE_PAIRS:-}"
  min_time="${MIN_TIME:-}"
else
  pairs="${PAIRS:-2000}"
  engine_pairs="${ENGINE_PAIRS:-200}"
  min_time="${MIN_TIME:-0.02}"
fi

reports="${REPORTS_DIR:-$root/reports}"
bin="${BUILD_DIR:-$root/build}/bin"
logs="$reports/logs"
mkdir -p "$logs"
steps=6
step_number=0
started=$SECONDS
terminal=0
if [ -t 2 ]; then terminal=1; fi

# The fraction done (0..100) a step's log shows last: "NN%" (ProgressBar's
# lines) or "t = X / Y" (simulate's progress); empty when it shows neither.
percent_of() {
  local text
  text="$(tail -c 4000 "$1" 2>/dev/null | tr '\r' '\n')"
  local p
  p="$(printf '%s\n' "$text" | grep -oE '[0-9]{1,3}%' | tail -n 1 | tr -d '%')"
  if [ -n "$p" ]; then
    echo "$p"
    return
  fi
  printf '%s\n' "$text" | grep -oE 't = [0-9.]+ / [0-9.]+' | tail -n 1 |
    awk '{ if ($5 > 0) printf "%d\n", 100 * $3 / $5 }'
}

draw() {  # label elapsed_s percent(or empty) final(0/1)
  local label="$1" elapsed="$2" percent="$3" final="$4" bar=""
  if [ -n "$percent" ]; then
    local filled=$((percent * 30 / 100))
    bar="$(printf '%*s' "$filled" '' | tr ' ' '#')$(printf '%*s' $((30 - filled)) '')"
    bar=" [$bar] $(printf '%3d' "$percent")%"
  fi
  if [ "$terminal" = 1 ]; then
    printf '\r\033[K[%d/%d] %s%s %ds' "$step_number" "$steps" "$label" "$bar" "$elapsed" >&2
    if [ "$final" = 1 ]; then printf '\n' >&2; fi
  else
    printf '[%d/%d] %s%s %ds\n' "$step_number" "$steps" "$label" "$bar" "$elapsed" >&2
  fi
}

# run_step NAME LABEL COMMAND...: runs the command with its output in
# reports/logs/NAME.log, drawing its progress until it ends.
run_step() {
  local name="$1" label="$2"
  shift 2
  step_number=$((step_number + 1))
  local log="$logs/$name.log" start=$SECONDS
  "$@" >"$log" 2>&1 &
  local pid=$! last_line=$SECONDS
  draw "$label" 0 "" 0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 1
    if [ "$terminal" = 1 ] || [ $((SECONDS - last_line)) -ge 30 ]; then
      draw "$label" $((SECONDS - start)) "$(percent_of "$log")" 0
      last_line=$SECONDS
    fi
  done
  local status=0
  wait "$pid" || status=$?
  if [ "$status" -ne 0 ]; then
    [ "$terminal" = 1 ] && printf '\n' >&2
    echo "main.sh: '$label' failed (exit status $status); the end of $log:" >&2
    tail -n 30 "$log" >&2
    exit "$status"
  fi
  draw "$label done" $((SECONDS - start)) 100 1
}

run_step install "installing dependencies" "$root/scripts/install-deps.sh"
# Only what the job runs: the program and the two benchmark executables.
build_dir="${BUILD_DIR:-$root/build}"
build() {
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" &&
    cmake --build "$build_dir" --target clearance kernel_bench monitor_bench -j"$(nproc)"
}
run_step build "building clearance, kernel_bench and monitor_bench in $build_dir" build

validate=("$bin/clearance" validate --pairs "$pairs" --seed 1 --json "$reports/validation.json"
  --markdown "$reports/validation.md")
if [ -n "$engine_pairs" ]; then validate+=(--engine-pairs "$engine_pairs"); fi
run_step validate "validation, $pairs pairs per type" "${validate[@]}"

bench=("$bin/clearance" bench --json "$reports/bench.json" --markdown "$reports/bench.md" --plots "$reports")
if [ -n "$min_time" ]; then bench+=(--min-time "$min_time" --repetitions 1); fi
run_step bench "benchmarks${min_time:+ at $min_time s per case}" "${bench[@]}"

simulation="$reports/simulation"
run_step simulate "simulation of the mobile manipulator" \
  "$bin/clearance" simulate "$root/robots/scenarios/mobile_manipulator.yaml" --out "$simulation"
run_step screenshot "screenshot of its page (headless chromium)" \
  node "$root/web/screenshot.mjs" "$simulation/scene.html" "$simulation/scene.png"

echo
echo "Done in $((SECONDS - started)) s."
echo "Open in a browser (no server needed): $simulation/scene.html  (screenshot: $simulation/scene.png)"
echo "Reports: $reports/validation.md, $reports/bench.md, $reports/kernel_bench.png, $reports/monitor_loop.png"
echo "Simulation: $simulation/summary.json, trajectory.csv and path.png, clearance.png, potential.png, velocity.png"
echo "Logs of each step: $logs"
if [ "$full" = 0 ]; then echo "The full campaign (1,000,000 pairs per type, benchmarks at full time): ./scripts/main.sh --full"; fi
