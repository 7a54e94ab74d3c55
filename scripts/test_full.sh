#!/usr/bin/env bash
# `make test-full`: what the test command is too short for. Run it before handing in a change to a
# reader or to parallel code, and say in the note what it found.
#  1. long fuzzing of every fuzz target (FUZZ_SECONDS each, default 600)
#  2. ThreadSanitizer on the whole unit and integration suite, against a oneTBB built with TSan
#  3. the 5-million-point case: bounded memory and the time it takes (FullScale tests), and the
#     shift-invariance scenes too slow for the sanitizer run (FCPLAN_TEST_FULL=1)
#  4. a smoke reconstruction of the demo: its photos rendered and reconstructed with COLMAP
#     (scripts/reconstruct.sh; needs scripts/setup.sh --recon)
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
jobs=$(nproc)

echo "== [1/4] long fuzzing"
if [[ -f fuzz/CMakeLists.txt ]]; then scripts/fuzz.sh long "${FUZZ_SECONDS:-600}"; else echo "no fuzz targets"; fi

echo "== [2/4] ThreadSanitizer (build-tsan)"
# -O1 -g1 as in the other sanitizer builds (run_tests.sh): far faster to compile here, and what the
# sanitizers recommend.
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFCPLAN_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build build-tsan -j "$jobs" --target fcplan_tests
# Debian's libtbb is not instrumented, so TSan would miss every loop's fork and join and report
# each hand-off as a race (docs/input.md): the run loads a libtbb.so.12 built from Debian's own
# source of the same version with -fsanitize=thread instead (scripts/tsan_onetbb.sh). With it the
# whole suite runs under TSan (every stage, the real scenes' pipeline tests, the command line's
# determinism test with its binary built with TSan too): about 2 minutes here.
tsan_tbb=$(scripts/tsan_onetbb.sh build-tsan/onetbb)
loaded=$(LD_LIBRARY_PATH="$PWD/$tsan_tbb" ldd build-tsan/tests/fcplan_tests | awk '/libtbb\.so/ {print $3}')
[[ "$loaded" == "$PWD/$tsan_tbb/"* ]] ||
  { echo "test-full: the TSan tests would load ${loaded:-no libtbb}, not the instrumented $tsan_tbb" >&2; exit 1; }
echo "ThreadSanitizer run against the instrumented oneTBB: $loaded"
LD_LIBRARY_PATH="$PWD/$tsan_tbb${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
TSAN_OPTIONS="suppressions=$PWD/scripts/tsan.supp halt_on_error=1 second_deadlock_stack=1" \
  build-tsan/tests/fcplan_tests --gtest_brief=1

echo "== [3/4] the 5-million-point case, and the slow shift-invariance scenes"
FCPLAN_FULL_SCALE=1 FCPLAN_TEST_FULL=1 "$build"/tests/fcplan_tests --gtest_filter='*FullScale*:ShiftInvariance.*' --gtest_brief=1

echo "== [4/4] a smoke reconstruction of the demo (COLMAP)"
command -v colmap >/dev/null || { echo "test-full: colmap is missing; run scripts/setup.sh --recon" >&2; exit 1; }
smoke=$(mktemp -d "${TMPDIR:-/tmp}/fcplan-recon-smoke.XXXXXX")
"$build"/fcplan -q demo --out "$smoke/demo"
"$build"/fcplan -q render "$smoke/demo" --every 4 -o "$smoke/render"
nice -n 19 scripts/reconstruct.sh "$smoke/render" --fcplan "$build/fcplan" >"$smoke/score.json"
# The demo tower (points 0.25 m apart) photographed every 4 s: a smoke test of the chain (render,
# known model, database ids, triangulation, score), not of the plan. Measured 2026-12-22 (two
# runs, COLMAP's matching varies a little): 513 and 497 points, median 0.10 m from the cloud,
# 11.9 and 11.7 % within 0.5 m. Broken poses or conventions give next to no points, or points far
# off the surface (more than 0.15 m: over half the spacing).
python3 - "$smoke/score.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
n, acc, c = s["reconstructed_points"], s["accuracy_median_m"], s["completeness_pct"]["0.5"]
print(f"smoke reconstruction: {n} points, median {acc:.3f} m from the cloud, {c:.1f} % within 0.5 m")
if n < 200 or acc > 0.15 or c < 5:
    sys.exit("test-full: the smoke reconstruction is far below what the demo gives (see the figures above)")
EOF
rm -rf "$smoke"
