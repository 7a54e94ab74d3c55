#!/usr/bin/env bash
# `make test-full`: what the test command is too short for. Run it before handing in a change to a
# reader or to parallel code, and say in the note what it found.
#  1. long fuzzing of every fuzz target (FUZZ_SECONDS each, default 600)
#  2. ThreadSanitizer on the unit tests of the parallel stages (suppressions: scripts/tsan.supp)
#  3. the 5-million-point case: bounded memory and the time it takes (FullScale tests)
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
jobs=$(nproc)

echo "== [1/3] long fuzzing"
if [[ -f fuzz/CMakeLists.txt ]]; then scripts/fuzz.sh long "${FUZZ_SECONDS:-600}"; else echo "no fuzz targets"; fi

echo "== [2/3] ThreadSanitizer (build-tsan)"
# -O1 -g1 as in the other sanitizer builds (run_tests.sh): far faster to compile here, and what the
# sanitizers recommend.
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFCPLAN_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build build-tsan -j "$jobs" --target fcplan_tests
# The tests of the stages with parallel loops (oneTBB): skeleton (Decomposition), viewpoints and
# the visibility they share with evaluation (Viewpoints, Occupancy, Coverage, Evaluate, Clearance),
# planning (Planner, SafeSpace, the tour solver's determinism), trajectory, and the end-to-end
# determinism of the command line (built with TSan too). The one-versus-all-threads tests alone
# were 8 tests; these are 59 (Parallel.* checks that two threads really run), a few minutes under TSan here.
# Debian's libtbb is not instrumented, so TSan would miss every loop's fork and join and report
# each hand-off as a race (docs/input.md): the run loads a libtbb.so.12 built from Debian's own
# source of the same version with -fsanitize=thread instead (scripts/tsan_onetbb.sh).
tsan_tbb=$(scripts/tsan_onetbb.sh build-tsan/onetbb)
loaded=$(LD_LIBRARY_PATH="$PWD/$tsan_tbb" ldd build-tsan/tests/fcplan_tests | awk '/libtbb\.so/ {print $3}')
[[ "$loaded" == "$PWD/$tsan_tbb/"* ]] ||
  { echo "test-full: the TSan tests would load ${loaded:-no libtbb}, not the instrumented $tsan_tbb" >&2; exit 1; }
echo "ThreadSanitizer run against the instrumented oneTBB: $loaded"
tsan_filter='*Thread*:*Determin*:*Parallel*:Decomposition.*:Viewpoints.*:Occupancy.*:Coverage.*:Evaluate.*:Clearance.*:Planner.*:SafeSpace.*:OptimiseTrajectory.*'
LD_LIBRARY_PATH="$PWD/$tsan_tbb${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
TSAN_OPTIONS="suppressions=$PWD/scripts/tsan.supp halt_on_error=1 second_deadlock_stack=1" \
  build-tsan/tests/fcplan_tests --gtest_filter="$tsan_filter" --gtest_brief=1

echo "== [3/3] the 5-million-point case"
FCPLAN_FULL_SCALE=1 "$build"/tests/fcplan_tests --gtest_filter='*FullScale*' --gtest_brief=1
