#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang) and runs them.
#   scripts/fuzz.sh replay-and-short [S] [BUILD]  replay each seed corpus, then fuzz each target for 10 s
#                                                (the test command passes its clang build-check as BUILD)
#   scripts/fuzz.sh long [SECONDS] [BUILD]         fuzz each target for SECONDS (default 600; make test-full)
# Without BUILD the targets are built in build-fuzz.
# Targets are $build/fuzz/fuzz_<name>; seed corpora fuzz/corpus/<name>/ (committed). New inputs
# found while fuzzing go to $build/corpus-work/<name>/, never into the committed corpus. A crash
# makes this script fail and leaves the input in $build/crashes/: turn it into a regression test.
set -euo pipefail
mode=${1:-replay-and-short}
seconds=${2:-600}
short=${2:-10}
build=${3:-}
cd "$(dirname "$0")/.."
if [[ -z "$build" ]]; then
  # A build of its own (make test-full); run_tests.sh passes its build-check instead.
  build=build-fuzz
  command -v clang++ >/dev/null || { echo "fuzz: clang++ is missing (scripts/setup.sh installs clang)" >&2; exit 1; }
  # -O1 -g1: fast to compile (see run_tests.sh), still the optimisation level libFuzzer's docs use.
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DFCPLAN_FUZZ=ON \
    -DFCPLAN_BUILD_TESTS=OFF -DFCPLAN_BUILD_BENCH=OFF -DFCPLAN_BUILD_APPS=OFF >/dev/null
  cmake --build "$build" -j "$(nproc)"
fi
mkdir -p $build/crashes
# One target: its replay, then its fuzzing; what it says goes to $build/<name>.summary.
fuzz_one() {
  local bin=$1 name seeds work t seed
  name=$(basename "$bin"); name=${name#fuzz_}
  seeds=fuzz/corpus/$name
  work=$build/corpus-work/$name
  mkdir -p "$work"
  exec >"$build/$name.summary" 2>&1
  if [[ -d "$seeds" ]]; then
    echo "fuzz: $name: replaying $(ls "$seeds" | wc -l) seed inputs"
    "$bin" -runs=0 "$seeds" >/dev/null 2>$build/$name.replay.log || { echo "fuzz: $name: a seed input crashes it:"; tail -30 $build/$name.replay.log; return 1; }
  fi
  # The test command's short run uses a fixed seed, so that its mutations are the same on every
  # machine and every run (a crash it finds is found again, and CI never fails by luck); the long
  # run of make test-full draws a new seed each time, to explore.
  if [[ "$mode" == long ]]; then t=$seconds; seed=0; else t=$short; seed=1; fi
  echo "fuzz: $name: fuzzing for $t s (seed $([[ $seed == 0 ]] && echo random || echo $seed))"
  if ! "$bin" -seed=$seed -max_total_time="$t" -timeout=10 -rss_limit_mb=2048 -artifact_prefix=$build/crashes/"$name"- \
       -print_final_stats=1 "$work" ${seeds:+$([[ -d $seeds ]] && echo "$seeds")} >$build/$name.log 2>&1; then
    echo "fuzz: $name: FOUND A CRASH (input in $build/crashes/):"; tail -40 $build/$name.log; return 1
  else
    grep -E "stat::number_of_executed_units" $build/$name.log | sed "s/^/fuzz: $name: /" || true
  fi
}
# Each target runs on one core: as many at once as there are cores, each for its full time.
status=0
bins=()
for bin in $build/fuzz/fuzz_*; do [[ -x "$bin" ]] && bins+=("$bin"); done
pids=()
for bin in "${bins[@]}"; do
  while (( $(jobs -rp | wc -l) >= $(nproc) )); do wait -n || true; done
  fuzz_one "$bin" &
  pids+=($!)
done
for i in "${!bins[@]}"; do
  wait "${pids[$i]}" || status=1
  name=$(basename "${bins[$i]}"); cat "$build/${name#fuzz_}.summary"
done
exit $status
