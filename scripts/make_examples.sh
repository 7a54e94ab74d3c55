#!/usr/bin/env bash
# Regenerates docs/examples/demo-tower: the demo scene's plan (`fcplan demo`, as `make demo` runs it)
# and its missions for every export format. tests/io/mission_example_test.cpp exports the committed
# plan files again with the same commands and compares the structure with the committed missions.
#   scripts/make_examples.sh [BUILD]     (default build/, a Release build with the fcplan binary)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
fcplan="$here/${1:-build}/fcplan"
[[ -x "$fcplan" ]] || { echo "make_examples: $fcplan is missing: build first (make build)" >&2; exit 1; }
out="$here/docs/examples/demo-tower"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# 1. The plan: the demo's tower; the plan folder keeps what `fcplan export` reads.
"$fcplan" demo --out "$work/plan"
rm -rf "$out"
mkdir -p "$out/ardupilot" "$out/path"
cp "$work/plan/viewpoints.csv" "$work/plan/path.csv" "$work/plan/report.json" "$work/plan/trajectory_pieces.json" "$out/"
if [[ -f "$work/plan/photos.csv" ]]; then cp "$work/plan/photos.csv" "$out/"; fi

# 2. The missions, placed at PX4's simulator home in Zurich (the origin docs/flight-export.md uses;
# 488 m is taken as the ellipsoidal height), so they also fly in PX4's SITL as they are.
origin=47.3977,8.5456,488
# The trajectory flown through (the default), for each format; then the stop-and-go path for PX4.
"$fcplan" export "$out" --origin "$origin" --format all
"$fcplan" export "$out" --origin "$origin" --format qgc --autopilot ardupilot --out "$out/ardupilot/mission.plan" --no-setpoints
"$fcplan" export "$out" --origin "$origin" --format qgc --follow path --out "$out/path/mission.plan" --no-setpoints
du -sh "$out"
