#!/usr/bin/env bash
# Fuzzing: builds the libFuzzer harnesses of fuzz/ with clang in build-fuzz
# (CLEARANCE_FUZZ=ON: ASan + UBSan + coverage; only the fuzzer targets) and
# runs each harness for its share of SECONDS (SECONDS in all), from a scratch
# copy of its seed corpus fuzz/corpus/<name>/ (the repository's corpus does
# not grow). Fails (non-zero) on any crash, sanitizer report, contract
# abort(), leak, timeout (-timeout=30 s per input, FUZZ_TIMEOUT to change:
# legitimate inputs took up to 9.3 s instrumented on a 2-core machine
# running builds beside it, e.g. a scenario stepped by the scenario
# harness, 0.09 s in a release build; a hang still stops the run) or out-of-memory
# (-rss_limit_mb=2048); the reproducer is left in build-fuzz/findings/<name>/
# with the log. Prints, per harness, executions per second, libFuzzer's
# final coverage (cov: edges, ft: features) and the corpus size.
#
#   scripts/fuzz.sh SECONDS            e.g. scripts/fuzz.sh 300
#   FUZZ_HARNESSES="urdf mesh" scripts/fuzz.sh 60     a subset
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -ne 1 ] || ! [[ "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh SECONDS (total over every harness)" >&2
  exit 2
fi
total="$1"
"$root/scripts/install-deps.sh"

build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
read -r -a harnesses <<< "${FUZZ_HARNESSES:-urdf mesh scenario kernels monitor}"
# Longest input per harness (bytes): the URDF seeds reach 30 KiB, a kernel
# record is under 200 bytes.
declare -A max_len=([urdf]=65536 [mesh]=16384 [scenario]=16384 [kernels]=512 [monitor]=1024)

targets=()
for h in "${harnesses[@]}"; do targets+=("${h}_fuzzer"); done
mkdir -p "$build"
start=$(date +%s)
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEARANCE_FUZZ=ON \
  -DCLEARANCE_BUILD_TESTS=OFF -DCLEARANCE_BUILD_BENCHMARKS=OFF -DCLEARANCE_BUILD_PYTHON=OFF > "$build/configure.log" \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
echo "fuzz: built in $(( $(date +%s) - start )) s"

share=$(( total / ${#harnesses[@]} ))
if [ "$share" -lt 1 ]; then share=1; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
# Leaks allocated inside assimp are its own (fuzz/lsan.supp says which).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
scratch="$(mktemp -d "${TMPDIR:-/tmp}/clearance_fuzz_corpus_XXXXXX")"
trap 'rm -rf "$scratch"' EXIT

failed=()
summary=()
for h in "${harnesses[@]}"; do
  findings="$build/findings/$h"
  mkdir -p "$findings" "$scratch/$h"
  cp -R "$root/fuzz/corpus/$h/." "$scratch/$h/"
  log="$findings/fuzz.log"
  echo "fuzz: $h for $share s (max_len ${max_len[$h]})"
  rc=0
  "$build/bin/${h}_fuzzer" -max_total_time="$share" -timeout="${FUZZ_TIMEOUT:-30}" -rss_limit_mb=2048 -max_len="${max_len[$h]}" \
    -print_final_stats=1 -artifact_prefix="$findings/" "$scratch/$h" > "$log" 2>&1 || rc=$?
  # libFuzzer's last status line: "#N DONE cov: C ft: F corp: N/SIZE ... exec/s: E ...".
  last="$(grep -E '^#[0-9]+' "$log" | tail -1 || true)"
  cov="$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<< "$last")"
  ft="$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<< "$last")"
  execs="$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -1)"
  runs="$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -1)"
  files=$(find "$scratch/$h" -type f | wc -l)
  bytes=$(find "$scratch/$h" -type f -printf '%s\n' | awk '{ s += $1 } END { printf "%.0f", s / 1024 }')
  line="$(printf '%-9s %8s execs/s %10s runs  cov %6s  ft %7s  corpus %5s files %6s KiB' "$h" "${execs:-?}" \
    "${runs:-?}" "${cov:-?}" "${ft:-?}" "$files" "$bytes")"
  if [ "$rc" -ne 0 ]; then
    line="$line  FAILED (exit $rc; $log)"
    failed+=("$h")
    grep -E "ERROR: |FUZZ FINDING|SUMMARY: |Test unit written to|runtime error" "$log" | head -20 || true
  fi
  summary+=("$line")
done

echo
echo "fuzz: $total s over ${#harnesses[@]} harnesses ($share s each)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}; reproducers in $build/findings/" >&2
  exit 1
fi
echo "fuzz: no findings"
