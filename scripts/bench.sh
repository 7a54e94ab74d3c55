#!/usr/bin/env bash
# `make bench`: the planner benchmark on the three scenes (scripts/bench.py), their missions
# (scripts/bench_export.py), the sorties and fleets (scripts/bench_fleet.py) and the tour solver's.
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
python3 scripts/bench.py --build "$build" "${@:2}"
python3 scripts/bench_export.py --build "$build"
python3 scripts/bench_fleet.py --build "$build"
if [[ -x scripts/bench_tsp.sh ]]; then scripts/bench_tsp.sh "$build"; fi
