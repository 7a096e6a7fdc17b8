#!/usr/bin/env bash
# ThreadSanitizer: builds, in build-tsan with g++ -fsanitize=thread
# (CLEARANCE_TSAN=ON), only the test executables whose source starts threads
# (grep for std::thread / std::async / std::jthread in tests/*/*_test.cpp;
# today monitor_test, whose "Queries on a const monitor from several
# threads" runs the const queries concurrently), and runs every test in them.
# Any data race or other TSan report fails the run (halt_on_error, non-zero
# exit). FCL and libccd are not instrumented: these tests link them (every
# test links clearance::validation) but do not call them, so no suppressions
# are needed; a test that uses FCL from threads would need one, with its
# reason, in scripts/tsan.supp.
#
#   scripts/tsan.sh                  every test of those executables
#   TSAN_FILTER='*Thread*' scripts/tsan.sh    a gtest filter
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${TSAN_BUILD_DIR:-$root/build-tsan}"

mapfile -t sources < <(grep -lE 'std::(thread|async|jthread)' "$root"/tests/*/*_test.cpp | sort)
if [ ${#sources[@]} -eq 0 ]; then
  echo "tsan: no test starts a thread" >&2
  exit 1
fi
targets=()
for s in "${sources[@]}"; do targets+=("$(basename "$s" .cpp)"); done
echo "tsan: ${targets[*]}"

mkdir -p "$build"
start=$(date +%s)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEARANCE_TSAN=ON \
  -DCLEARANCE_BUILD_BENCHMARKS=OFF -DCLEARANCE_BUILD_PYTHON=OFF > "$build/configure.log" \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
echo "tsan: built in $(( $(date +%s) - start )) s"

export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:exitcode=66${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
status=0
for t in "${targets[@]}"; do
  echo "tsan: running $t"
  "$build/bin/$t" --gtest_filter="${TSAN_FILTER:-*}" --gtest_brief=1 || { echo "tsan: $t FAILED" >&2; status=1; }
done
if [ "$status" -eq 0 ]; then echo "tsan: no reports"; fi
exit "$status"
