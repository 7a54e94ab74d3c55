#!/usr/bin/env python3
"""The sorties and fleet benchmark (issue 22): MBS with a 300 s battery budget and Pipe with three
drones, each beside the same scene's single flight, several runs each. The targets are checked here
from the plan folders' own files, independently of the planner's figures: every sortie's
trajectory.csv within the budget and within 0.5 m of home at both ends, the drones' separation
on their trajectory.csv rows (0.1 s apart) placed at each sortie's start_s, and, with a budget,
every sortie's mission as `fcplan export` writes it (its mission_check_NN.json estimate) within
the budget too.

Usage: scripts/bench_fleet.py [--build build] [--runs 3]
Writes the "sorties and fleets" section of docs/benchmark.md. Only the Python standard library."""
import argparse
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.environ.get("FCPLAN_SHARED", os.path.join(ROOT, "..", "shared"))
sys.path.insert(0, HERE)
from bench import machine  # noqa: E402

BEGIN, END = "<!-- BEGIN sorties benchmark", "<!-- END sorties benchmark -->"
CASES = [
    {"name": "MBS, B = 300 s", "scene": "mbs", "cloud": "scenes/mbs_full.pcd", "config": "configs/mbs.yaml",
     "set": ["mission.flight_budget_s=300"], "budget": 300.0},
    {"name": "Pipe, K = 3 drones", "scene": "pipe", "cloud": "scenes/pipe.pcd", "config": "configs/pipe.yaml",
     "set": ["mission.drones=3"], "budget": None},
]


def plan(cli, case, extra, out):
    cmd = [cli, "-q", "plan", os.path.join(SHARED, case["cloud"]), "-c", os.path.join(ROOT, case["config"]),
           "--out", out, "--no-view"]
    for s in extra:
        cmd += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = (time.monotonic() - t0) * 1000.0
    if p.returncode != 0:
        raise SystemExit(f"bench_fleet: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-400:]}")
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f), wall


def rows(path):
    with open(path) as f:
        return [[float(x) for x in r] for r in list(csv.reader(f))[1:]]


def check_folder(out, budget):
    """The sorties' own figures from their files."""
    with open(os.path.join(out, "sorties.json")) as f:
        sj = json.load(f)
    homes = sj["homes_m"]
    worst_end, longest, flights = 0.0, 0.0, []
    for s in sj["sorties"]:
        r = rows(os.path.join(out, "sorties", f"{s['id']:02d}", "trajectory.csv"))
        home = homes[s["drone"] - 1]
        for row in (r[0], r[-1]):
            worst_end = max(worst_end, math.dist(row[1:4], home))
        longest = max(longest, r[-1][0])
        flights.append((s["drone"], round(s["start_s"] / 0.1), r))
    # Separation: every pair of drones at the rows they share (0.1 s apart from each start).
    nearest = math.inf
    for i, (di, si, ri) in enumerate(flights):
        for dj, sj_, rj in flights[i + 1:]:
            if di == dj:
                continue
            lo, hi = max(si, sj_), min(si + len(ri), sj_ + len(rj))
            for k in range(lo, hi):
                nearest = min(nearest, math.dist(ri[k - si][1:4], rj[k - sj_][1:4]))
    return {"sorties": len(sj["sorties"]), "longest_s": longest, "worst_end_m": worst_end,
            "within_budget": budget is None or longest <= budget, "min_separation_m": nearest,
            "makespan_s": sj["makespan_s"], "total_flight_s": sj["total_flight_s"],
            "lower_bound_s": sj["lower_bound_s"], "lower_bound_sorties": sj["lower_bound_sorties"],
            "one_flight_closed_s": sj["one_flight_s"], "waits_s": sj["waits_s"], "resplits": sj["resplits"]}


ORIGIN = "47.3977,8.5456,488"


def export_missions(cli, out):
    """`fcplan export` of every sortie, or of the single flight (its defaults: follow mode,
    QGroundControl and DJI WPML), and each one's longest estimated flight of the formats, take-off
    and landing included."""
    cmd = [cli, "-q", "export", out, "--origin", ORIGIN, "--format", "qgc,wpml"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"bench_fleet: {' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-400:]}")
    files = ["mission_check.json"]
    if os.path.exists(os.path.join(out, "sorties.json")) and not os.path.exists(os.path.join(out, "trajectory.csv")):
        with open(os.path.join(out, "sorties.json")) as f:
            files = [f"mission_check_{s['id']:02d}.json" for s in json.load(f)["sorties"]]
    missions = []
    for name in files:
        with open(os.path.join(out, name)) as f:
            missions.append(max(e["estimated_flight_s"] for e in json.load(f)["exports"]))
    return missions


def compute_ms(r):
    """Reading to the last flight planned: the path, the trajectory with its checks, the photos, and
    the sorties (with several, the single flight's trajectory is not in the plan; the split reports its time)."""
    t, s = r["timings_ms"], r.get("sorties") or {}
    if t["trajectory"] is not None:
        single = t["trajectory"] + r["trajectory"]["time_ms"]["checks"] + (t["photos"] or 0.0)
    else:
        single = s["single_flight_ms"]
    return t["read"] + t["path_total"] + single + (s.get("time_ms") or 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--markdown", default=os.path.join(ROOT, "docs", "benchmark.md"))
    args = ap.parse_args()
    cli = os.path.join(args.build, "fcplan")
    tmp = tempfile.mkdtemp(prefix="fcplan-fleet-")
    results = []
    for case in CASES:
        one, split = [], []
        for i in range(args.runs):  # interleaved, so that the machine's load falls on both alike
            print(f"bench_fleet: {case['name']} run {i + 1}/{args.runs}", file=sys.stderr)
            out = os.path.join(tmp, "one")
            r, wall = plan(cli, case, [], out)
            if case["budget"] and i == 0:
                one_mission_s = export_missions(cli, out)[0]
            one.append((r, wall))
            shutil.rmtree(out, ignore_errors=True)
            out = os.path.join(tmp, "split")
            r, wall = plan(cli, case, case["set"], out)
            checked = check_folder(out, case["budget"])
            if case["budget"]:  # the missions are deterministic: exported once
                checked["missions_s"] = export_missions(cli, out) if i == 0 else split[0][2]["missions_s"]
            split.append((r, wall, checked))
            shutil.rmtree(out, ignore_errors=True)
        med = lambda xs: statistics.median(xs)
        one_exec = med([r["metrics"]["execution_time_s"] for r, _ in one])
        one_cov = med([r["metrics"]["trajectory_coverage"] for r, _ in one])
        c = [x[2] for x in split]
        results.append({
            "case": case, "one_exec_s": one_exec, "one_cov": one_cov,
            "cov": med([r["metrics"]["trajectory_coverage"] for r, _, _ in split]),
            "sorties": [x["sorties"] for x in c],
            "longest_s": max(x["longest_s"] for x in c), "worst_end_m": max(x["worst_end_m"] for x in c),
            "min_sep": min(x["min_separation_m"] for x in c),
            "total_s": med([x["total_flight_s"] for x in c]), "makespan_s": med([x["makespan_s"] for x in c]),
            "lower_bound_s": med([x["lower_bound_s"] for x in c]),
            "lower_bound_sorties": c[0]["lower_bound_sorties"], "one_closed_s": med([x["one_flight_closed_s"] for x in c]),
            "waits_s": med([x["waits_s"] for x in c]), "resplits": [x["resplits"] for x in c],
            "wall_ratio": med([w for _, w, _ in split]) / med([w for _, w in one]),
            "compute_ratio": med([compute_ms(r) for r, _, _ in split]) / med([compute_ms(r) for r, _ in one]),
            "one_wall_ms": med([w for _, w in one]), "wall_ms": med([w for _, w, _ in split]),
            "missions_s": c[0].get("missions_s"), "swap_s": split[0][0]["sorties"]["swap_s"],
            "one_mission_s": one_mission_s if case["budget"] else None,
        })
    shutil.rmtree(tmp, ignore_errors=True)

    md = [BEGIN + " (written by scripts/bench_fleet.py; edit the script, not this part) -->", "",
          "## Sorties and fleets (issue 22)", "",
          f"{machine()}, {time.strftime('%Y-%m-%d')}; Release build, the scene presets with the one setting shown, "
          f"{args.runs} runs each, interleaved with the same preset's single flight; medians (worst case for the "
          "per-sortie checks). The checks read the plan folder's files: each sortie's trajectory.csv (its last row's "
          "time, its first and last rows' distance from its home in sorties.json), and the separation of the drones "
          "at their trajectory.csv rows placed at each sortie's start_s. The single flight is the preset's (MBS's and "
          "Pipe's are open: planning.return_home false); `closed` is the single flight home again that the sorties "
          "are cut from. The makespan counts mission.swap_s on the ground between one drone's sorties. `missions` "
          f"are `fcplan export DIR --origin {ORIGIN}`'s estimates of each sortie's mission (follow mode, the longest "
          "of QGroundControl and DJI WPML, take-off and landing included), read from its mission_check_NN.json. "
          "Timings on a machine shared with other builds are noisy; the ratios come from interleaved runs.", "",
          "| case | sorties | longest sortie | ends from home | min separation | union coverage (single) | "
          "total flight (x single) | makespan (x single) | lower bound (gap) | waits | compute ms (x single) | "
          "wall ms (x single) |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        single = r["one_exec_s"]
        gap_base = r["total_s"] if r["case"]["budget"] else r["makespan_s"]
        sep = "none in the air at once" if math.isinf(r["min_sep"]) else f"{r['min_sep']:.2f} m"
        md.append(
            f"| {r['case']['name']} | {'/'.join(map(str, r['sorties']))} (bound {r['lower_bound_sorties']}) | "
            f"{r['longest_s']:.1f} s | {r['worst_end_m']:.2f} m | {sep} | {r['cov']:.2f} % ({r['one_cov']:.2f} %) | "
            f"{r['total_s']:.1f} s ({r['total_s'] / single:.2f}x) | {r['makespan_s']:.1f} s ({r['makespan_s'] / single:.2f}x) | "
            f"{r['lower_bound_s']:.1f} s ({100 * (gap_base / r['lower_bound_s'] - 1):.1f} %) | {r['waits_s']:.1f} s | "
            f"{r['compute_ratio']:.2f}x | {r['wall_ms']:.0f} ({r['wall_ratio']:.2f}x) |")
    md += ["", "Targets (issue 22), from the figures above:"]
    for r in results:
        single, b = r["one_exec_s"], r["case"]["budget"]
        checks = []
        if b:
            checks += [(f"every sortie <= {b:.0f} s", r["longest_s"] <= b),
                       (f"every exported mission <= {b:.0f} s", max(r["missions_s"]) <= b),
                       ("ends within 0.5 m of home", r["worst_end_m"] <= 0.5),
                       ("total flight <= 1.25x single", r["total_s"] <= 1.25 * single)]
        else:
            checks += [("makespan <= 0.40x single", r["makespan_s"] <= 0.40 * single),
                       ("separation >= 5 m", r["min_sep"] >= 5.0)]
        checks += [("union coverage >= single - 0.3", r["cov"] >= r["one_cov"] - 0.3),
                   ("compute <= 2x single (noisy)", r["compute_ratio"] <= 2.0)]
        md.append(f"- {r['case']['name']}: " + "; ".join(f"{n} {'met' if ok else 'NOT met'}" for n, ok in checks))
    for r in results:
        if r["missions_s"]:
            single = r["one_exec_s"]
            md += ["", f"{r['case']['name']}: the sorties' missions as exported: " +
                   " / ".join(f"{m:.1f} s" for m in r["missions_s"]) +
                   f" (longest {max(r['missions_s']):.1f} s; together {sum(r['missions_s']):.1f} s, "
                   f"{sum(r['missions_s']) / single:.2f}x the single flight's trajectory, "
                   f"{sum(r['missions_s']) / r['one_mission_s']:.2f}x the single flight's mission of "
                   f"{r['one_mission_s']:.1f} s, which does not return home); mission.swap_s = "
                   f"{r['swap_s']:.0f} s between sorties."]
    md += ["", "The flight times, coverage, separation and sortie counts are deterministic (the same in every run); "
           "only the milliseconds and their ratios vary with the machine's load."]
    md += ["", "Single flights: " + "; ".join(
        f"{r['case']['scene']} {r['one_exec_s']:.1f} s (closed {r['one_closed_s']:.1f} s), {r['one_wall_ms']:.0f} ms wall"
        for r in results) + ".", "", END]
    text = open(args.markdown).read()
    section = "\n".join(md)
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    text = pattern.sub(lambda _: section, text) if pattern.search(text) else text.rstrip() + "\n\n" + section + "\n"
    with open(args.markdown, "w") as f:
        f.write(text.rstrip() + "\n")
    print(section)


if __name__ == "__main__":
    main()
