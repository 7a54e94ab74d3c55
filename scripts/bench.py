#!/usr/bin/env python3
"""The benchmark: runs `fcplan plan` on the paper's three scenes with their presets, several times,
and writes a table in the shape of the paper's Table I beside the original implementation's figures
(../shared/BENCHMARK.md), plus the Table II ablations and a scaling run.

Usage: scripts/bench.py [--build build] [--runs 5] [--scenes pipe,christ,mbs] [--no-ablation] [--no-scaling] [--no-multiview] [--no-full-scale]
Writes docs/benchmark.md (the "Planner" part; other sections of the file are kept) and bench/results.json.
Only the Python standard library is used."""
import argparse
import json
import os
import platform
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

# The evaluation clouds and presets of BENCHMARK.md.
SCENES = {
    "pipe": {"cloud": "scenes/pipe.pcd", "config": "configs/pipe.yaml", "reference": "reference/fc-planner/pipe_trajectory.txt"},
    "christ": {"cloud": "scenes/christ_full.pcd", "config": "configs/christ.yaml", "reference": "reference/fc-planner/christ_trajectory.txt"},
    "mbs": {"cloud": "scenes/mbs_full.pcd", "config": "configs/mbs.yaml", "reference": "reference/fc-planner/mbs_trajectory.txt"},
}
# BENCHMARK.md: the original's committed trajectories under this metric, and its fresh runs on a
# machine of this kind (2 cores, AMD EPYC, Debian 12).
REFERENCE = {
    "pipe": {"trajectory_coverage": 97.65, "path_length_m": 1343.5, "execution_time_s": 879.7, "min_clearance_m": 1.48,
             "ssd_ms": 100.6, "map_vp_ms": 79.5 + 80.9, "planning_ms": 410.9, "path_total_ms": 762.5, "trajectory_ms": 1546.6,
             "viewpoints": 184},
    "christ": {"trajectory_coverage": 96.81, "path_length_m": 469.2, "execution_time_s": 340.2, "min_clearance_m": 1.17,
               "ssd_ms": 84.2, "map_vp_ms": 23.5 + 133.3, "planning_ms": 465.1, "path_total_ms": 734.1, "trajectory_ms": 295.2,
               "viewpoints": 88},
    "mbs": {"trajectory_coverage": 93.25, "path_length_m": 1391.8, "execution_time_s": 931.0, "min_clearance_m": 0.92,
            "ssd_ms": 186.4, "map_vp_ms": 59.4 + 103.6, "planning_ms": 521.4, "path_total_ms": 926.8, "trajectory_ms": 1640.2,
            "viewpoints": 186},
}
PAPER = {  # Table I, FC-Planner rows (its own metric; i9-13900K, 24 cores)
    "pipe": {"comp_ms": 1614.8, "viewpoints": 210, "path_m": 1440.4, "exec_s": 1033.4, "coverage": 97.5},
    "christ": {"comp_ms": 506.7, "viewpoints": 111, "path_m": 530.4, "exec_s": 386.9, "coverage": 99.7},
    "mbs": {"comp_ms": 954.3, "viewpoints": 185, "path_m": 1396.2, "exec_s": 1178.5, "coverage": 94.0},
}
PAPER_ABLATION = {  # Table II: NR, FC-Planner, GO (time ms / path m)
    "pipe": ((1461.5, 1480.1), (1614.8, 1440.4), (7126.7, 1381.9)),
    "christ": ((397.2, 581.2), (506.7, 530.4), (899.5, 493.4)),
    "mbs": ((843.2, 1561.9), (954.3, 1396.2), (4901.7, 1164.8)),
}


def machine():
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {model}, {platform.system()} {platform.release()}"


def get(d, path, default=None):
    for k in path.split("."):
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return default
        d = d[k]
    return d


def run_plan(cli, scene, extra, out_dir, cloud=None):
    s = SCENES[scene]
    cmd = [cli, "-q", "plan", cloud or os.path.join(SHARED, s["cloud"]), "-c", os.path.join(ROOT, s["config"]),
           "--out", out_dir, "--no-view"] + extra
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = (time.monotonic() - t0) * 1000.0
    report = None
    rp = os.path.join(out_dir, "report.json")
    if os.path.exists(rp):
        with open(rp) as f:
            report = json.load(f)
    return p.returncode, p.stderr.strip(), report, wall


def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def spread(values):
    values = [v for v in values if v is not None]
    return (min(values), max(values)) if values else None


def fmt(v, nd=1, unit=""):
    return "n/a" if v is None else f"{v:.{nd}f}{unit}"


def ratio(ours, ref, nd=2):
    return "" if ours is None or not ref else f" ({ours / ref:.{nd}f}x)"


def bench_scene(cli, scene, runs, tmp, extra=(), cloud=None):
    reports, errors = [], []
    for i in range(runs):
        out = os.path.join(tmp, f"{scene}-{i}")
        rc, err, report, wall = run_plan(cli, scene, list(extra), out, cloud)
        if report is None:
            errors.append(f"exit {rc}: {err.splitlines()[-1] if err else ''}")
            break
        report["_wall_ms"] = wall
        report["_exit"] = rc
        if rc != 0:
            errors.append(f"exit {rc}: {err.splitlines()[-1] if err else ''}")
        reports.append(report)
        shutil.rmtree(out, ignore_errors=True)
    return reports, errors


KEYS = {
    "read": "timings_ms.read", "decomposition": "timings_ms.decomposition", "map": "timings_ms.map",
    "viewpoints": "timings_ms.viewpoints", "planning": "timings_ms.planning",
    "path_total": "timings_ms.path_total", "trajectory": "timings_ms.trajectory",
    "viewpoint_count": "counts.viewpoints", "subspaces": "counts.subspaces",
    "path_length_m": "metrics.path_length_m", "coverage_path_m": "planning.path_length_m",
    "execution_time_s": "metrics.execution_time_s", "trajectory_coverage": "metrics.trajectory_coverage",
    "viewpoint_coverage": "metrics.viewpoint_coverage", "min_clearance_m": "metrics.min_clearance_m",
    "unsafe_samples": "metrics.unsafe_samples",
}


def to_path_ms(r):
    """Computation to the coverage path as BENCHMARK.md counts it: from reading the cloud."""
    a, b = get(r, "timings_ms.read"), get(r, "timings_ms.path_total")
    return None if a is None or b is None else a + b


def summarise(reports):
    out = {"to_path": {"median": med([to_path_ms(r) for r in reports]), "spread": spread([to_path_ms(r) for r in reports]),
                       "values": [to_path_ms(r) for r in reports]}}
    for name, path in KEYS.items():
        vals = [get(r, path) for r in reports]
        out[name] = {"median": med(vals), "spread": spread(vals), "values": vals}
    return out


def table_one(results, runs):
    lines = ["| scene | run | computation to path (ms, median [min-max]) | SSD / map+vp / planning (ms) | trajectory opt. (ms) | viewpoints | path (m) | exec. time (s) | traj. coverage (%) | vp coverage (%) | min clearance (m) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for scene, r in results.items():
        ref, paper = REFERENCE[scene], PAPER[scene]
        m = lambda k: r[k]["median"]
        sp = r["to_path"]["spread"]
        spread_txt = f" [{sp[0]:.0f}-{sp[1]:.0f}]" if sp else ""
        mapvp = None if m("map") is None and m("viewpoints") is None else (m("map") or 0) + (m("viewpoints") or 0)
        lines.append(
            f"| {scene} | fcplan ({runs} runs) | {fmt(m('to_path'))}{spread_txt}{ratio(m('to_path'), ref['path_total_ms'])} | "
            f"{fmt(m('decomposition'))} / {fmt(mapvp)} / {fmt(m('planning'))} | {fmt(m('trajectory'))}{ratio(m('trajectory'), ref['trajectory_ms'])} | "
            f"{fmt(m('viewpoint_count'), 0)} | {fmt(m('path_length_m'))}{ratio(m('path_length_m'), ref['path_length_m'])} | "
            f"{fmt(m('execution_time_s'))}{ratio(m('execution_time_s'), ref['execution_time_s'])} | {fmt(m('trajectory_coverage'), 2)} | "
            f"{fmt(m('viewpoint_coverage'), 2)} | {fmt(m('min_clearance_m'), 2)} |")
        lines.append(
            f"| {scene} | original, this machine kind | {ref['path_total_ms']} | {ref['ssd_ms']} / {ref['map_vp_ms']:.1f} / {ref['planning_ms']} | "
            f"{ref['trajectory_ms']} | {ref['viewpoints']} | {ref['path_length_m']} | {ref['execution_time_s']} | {ref['trajectory_coverage']} | n/a | {ref['min_clearance_m']} |")
        lines.append(
            f"| {scene} | paper Table I (24 cores, own metric) | {paper['comp_ms']} | | | {paper['viewpoints']} | {paper['path_m']} | {paper['exec_s']} | ({paper['coverage']}) | | |")
    return lines


# The issues' targets (viewpoints: issue 5; path and computation: issue 6; trajectory: issue 7).
TARGETS = {
    "pipe": {"viewpoint_count": 180, "viewpoint_coverage": 99.0, "to_path": 380, "coverage_path_m": 1209,
             "execution_time_s": 791, "trajectory_coverage": 99.0, "trajectory": 773},
    "christ": {"viewpoint_count": 80, "viewpoint_coverage": 99.0, "to_path": 365, "coverage_path_m": 422,
               "execution_time_s": 306, "trajectory_coverage": 99.0, "trajectory": 147},
    "mbs": {"viewpoint_count": 185, "viewpoint_coverage": 98.0, "to_path": 460, "coverage_path_m": 1252,
            "execution_time_s": 837, "trajectory_coverage": 98.0, "trajectory": 820},
}
AT_LEAST = {"viewpoint_coverage", "trajectory_coverage"}
TARGET_NAMES = [("viewpoint_count", "viewpoints", 0), ("viewpoint_coverage", "vp coverage %", 2), ("to_path", "to path ms", 0),
                ("coverage_path_m", "path m", 1), ("execution_time_s", "exec. s", 1), ("trajectory_coverage", "traj. coverage %", 2),
                ("trajectory", "traj. opt. ms", 0)]


def targets_table(results):
    lines = ["", "## Against the issues' targets", "",
             "Median of the runs above against the targets of issues 5 (viewpoints), 6 (planning) and 7 (trajectory); "
             "path is the coverage path (path.csv). A check mark: target met.", "",
             "| scene | " + " | ".join(n for _, n, _ in TARGET_NAMES) + " |", "| --- |" + " --- |" * len(TARGET_NAMES)]
    for scene, r in results.items():
        cells = []
        for key, _, nd in TARGET_NAMES:
            v, t = r[key]["median"], TARGETS[scene][key]
            if v is None:
                cells.append(f"n/a (target {t})")
                continue
            ok = v >= t if key in AT_LEAST else v <= t
            cells.append(f"{v:.{nd}f} {'✓' if ok else '✗'} ({'≥' if key in AT_LEAST else '≤'} {t})")
        lines.append(f"| {scene} | " + " | ".join(cells) + " |")
    return lines


# Issue 25's multi-view targets: share of the evaluation cloud seen from >= 3 photos with
# `--set capture.min_views=3`, and that run's execution time (at most +15 %), photo rate (at most 2
# a second) and computation to the coverage path (at most 2x) against min_views 1.
MULTIVIEW_SEEN_3 = {"pipe": 99.0, "christ": 99.0, "mbs": 98.0}
MULTIVIEW_RUNS = 3


def multiview_runs(cli, scenes, tmp):
    """min_views 3 on each scene (MULTIVIEW_RUNS runs), against the main runs' min_views 1."""
    out = {}
    for scene in scenes:
        print(f"bench: {scene} min_views 3, {MULTIVIEW_RUNS} runs", file=sys.stderr)
        reports, errors = bench_scene(cli, scene, MULTIVIEW_RUNS, tmp, ["--set", "capture.min_views=3"])
        s = summarise(reports)
        for name, path in (("seen_3", "capture.seen_from_at_least_percent.3"), ("covered", "capture.covered_percent"),
                           ("photos", "capture.photos"), ("for_views", "capture.for_min_views"),
                           ("photos_per_s", "capture.photos_per_s"), ("max_in_1_s", "capture.max_photos_in_1_s"),
                           ("photos_ms", "timings_ms.photos")):
            s[name] = {"median": med([get(r, path) for r in reports])}
        out[scene] = {"k3": s, "errors": errors}
    return out


def multiview_table(multiview, results, all_reports):
    lines = ["", "## Multi-view coverage (issue 25)", "",
             f"`--set capture.min_views=3` ({MULTIVIEW_RUNS} runs, medians) against the min_views-1 runs above. Photos from photos.csv; "
             "seen by >= 3 photos and covered (3 photos, two of them 10 deg apart) as report.json `capture` counts them on the "
             "evaluation cloud. Photos added: those the photo stage adds for points short of the rule (capture/multiview.hpp).", "",
             "| scene | seen by >= 3 photos, K = 1 -> K = 3 (%) | covered, K = 3 (%) | photos (added) | photos / s (max in 1 s) | "
             "exec. time K = 1 / K = 3 (s) | to path K = 1 / K = 3 (ms) | photo stage K = 3 (ms) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    checks = []
    for scene, row in multiview.items():
        k3, k1 = row["k3"], results[scene]
        m3 = lambda k: k3[k]["median"]
        seen_1 = med([get(r, "capture.seen_from_at_least_percent.3") for r in all_reports.get(scene, [])])
        e1, e3 = k1["execution_time_s"]["median"], m3("execution_time_s")
        p1, p3 = k1["to_path"]["median"], m3("to_path")
        lines.append(f"| {scene} | {fmt(seen_1, 2)} -> {fmt(m3('seen_3'), 2)} | {fmt(m3('covered'), 2)} | {fmt(m3('photos'), 0)} ({fmt(m3('for_views'), 0)}) | "
                     f"{fmt(m3('photos_per_s'), 2)} ({fmt(m3('max_in_1_s'), 0)}) | {fmt(e1)} / {fmt(e3)} | {fmt(p1)} / {fmt(p3)} | {fmt(m3('photos_ms'))} |")
        ok = lambda c: "✓" if c else "✗"
        if None not in (m3("seen_3"), e1, e3, p1, p3, m3("photos_per_s")):
            checks.append(f"{scene}: seen by 3 {m3('seen_3'):.2f} % {ok(m3('seen_3') >= MULTIVIEW_SEEN_3[scene])} (≥ {MULTIVIEW_SEEN_3[scene]}), "
                          f"exec. time {e3 / e1:.3f}x {ok(e3 <= 1.15 * e1)} (≤ 1.15), photos/s {m3('photos_per_s'):.2f} {ok(m3('photos_per_s') <= 2.0)} (≤ 2), "
                          f"to path {p3 / p1:.2f}x {ok(p3 <= 2.0 * p1)} (≤ 2)")
        for e in sorted(set(row["errors"])):
            checks.append(f"{scene}: {e}")
    return lines + ["", "Targets: " + "; ".join(checks) + "."]


def read_ascii_pcd(path):
    with open(path) as f:
        lines = f.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("DATA"))
    if lines[k].split()[1] != "ascii":
        return None
    return [tuple(float(v) for v in l.split()[:3]) for l in lines[k + 1:] if l.strip()]


def write_ascii_pcd(path, points):
    with open(path, "w") as f:
        f.write("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\nDATA ascii\n")
        for p in points:
            f.write(f"{p[0]:.4f} {p[1]:.4f} {p[2]:.4f}\n")


def scaling_runs(cli, tmp):
    """Christ tiled 1, 2, 4, 8 times, and the sparse against the dense clouds."""
    out = []
    base = read_ascii_pcd(os.path.join(SHARED, SCENES["christ"]["cloud"]))
    if base:
        ys = [p[1] for p in base]
        step = max(ys) - min(ys) + 10.0
        for tiles in (1, 2, 4, 8):
            cloud = os.path.join(tmp, f"christ_x{tiles}.pcd")
            write_ascii_pcd(cloud, [(x, y + k * step, z) for k in range(tiles) for (x, y, z) in base])
            print(f"bench: scaling christ x{tiles}", file=sys.stderr)
            reports, _ = bench_scene(cli, "christ", 1, tmp, ["--no-trajectory"], cloud)
            if reports:
                out.append((f"christ_full x{tiles}", reports[0]))
    for scene, sparse in (("christ", "scenes/christ.pcd"), ("mbs", "scenes/mbs.pcd")):
        print(f"bench: scaling {scene} sparse", file=sys.stderr)
        reports, _ = bench_scene(cli, scene, 1, tmp, ["--no-trajectory"], os.path.join(SHARED, sparse))
        if reports:
            out.append((sparse.split("/")[-1] + " (sparse)", reports[0]))
        reports, _ = bench_scene(cli, scene, 1, tmp, ["--no-trajectory"])
        if reports:
            out.append((SCENES[scene]["cloud"].split("/")[-1] + " (dense)", reports[0]))
    return out


def full_scale_run(build, tmp):
    """The 5-million-point case (issue 9): the FullScale gtest densifies MBS to 5 M points, runs
    `fcplan plan` on it in a child process and reports the child's wall time and peak memory."""
    out = os.path.join(tmp, "full_scale.json")
    env = dict(os.environ, FCPLAN_FULL_SCALE="1", FCPLAN_FULL_SCALE_JSON=out)
    print("bench: the 5-million-point case (FullScale test, a few minutes)", file=sys.stderr)
    p = subprocess.run([os.path.join(build, "tests", "fcplan_tests"), "--gtest_filter=FullScale.*"], env=env,
                       capture_output=True, text=True)
    if not os.path.exists(out):
        return {"error": (p.stdout + p.stderr).strip().splitlines()[-1:] or ["no output"]}
    with open(out) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--scenes", default="pipe,christ,mbs")
    ap.add_argument("--no-ablation", action="store_true")
    ap.add_argument("--no-scaling", action="store_true")
    ap.add_argument("--no-multiview", action="store_true")
    ap.add_argument("--no-full-scale", action="store_true")
    ap.add_argument("--markdown", default=os.path.join(ROOT, "docs", "benchmark.md"))
    ap.add_argument("--json", default=os.path.join(ROOT, "bench", "results.json"))
    args = ap.parse_args()

    if not os.path.isdir(os.path.join(SHARED, "scenes")):
        sys.exit(f"bench: MISSING shared data: {os.path.join(SHARED, 'scenes')} (put shared/ beside the checkout or set FCPLAN_SHARED)")
    cli = os.path.join(args.build, "fcplan")
    if not os.path.exists(cli):
        sys.exit(f"bench: {cli} not found; build first (make build)")

    scenes = [s for s in args.scenes.split(",") if s]
    tmp = tempfile.mkdtemp(prefix="fcplan-bench-")
    results, notes, all_reports = {}, [], {}
    for scene in scenes:
        print(f"bench: {scene}, {args.runs} runs", file=sys.stderr)
        reports, errors = bench_scene(cli, scene, args.runs, tmp)
        all_reports[scene] = reports
        results[scene] = summarise(reports)
        for e in sorted(set(errors)):
            notes.append(f"{scene}: {e}")

    ablation = {}
    if not args.no_ablation:
        for scene in scenes:
            row = {}
            for label, extra in (("NR", ["--set", "planning.refine=false", "--no-eval"]),
                                 ("FC", ["--no-eval"]),
                                 ("GO", ["--set", "planning.mode=global", "--no-eval"])):
                print(f"bench: ablation {scene} {label}", file=sys.stderr)
                reports, errors = bench_scene(cli, scene, 3, tmp, extra + ["--no-trajectory"])
                s = summarise(reports)
                row[label] = (s["to_path"]["median"], s["coverage_path_m"]["median"], s["planning"]["median"])
            ablation[scene] = row

    multiview = {} if args.no_multiview else multiview_runs(cli, scenes, tmp)
    scaling = [] if args.no_scaling else scaling_runs(cli, tmp)
    full = None if args.no_full_scale else full_scale_run(args.build, tmp)

    md = ["<!-- BEGIN planner benchmark (written by scripts/bench.py; edit the script, not this part) -->",
          "## Planner: Table I shape",
          "",
          f"Machine: {machine()}. Date: {time.strftime('%Y-%m-%d')}. fcplan {get(all_reports.get(scenes[0], [{}])[0] if all_reports.get(scenes[0]) else {}, 'fcplan_version', '?')}, "
          f"Release build, `fcplan plan` with the scene presets (`configs/*.yaml`), {args.runs} runs per scene, medians (spread in brackets). "
          "Computation to the coverage path counts from reading the cloud to having the path, as the paper counts; trajectory "
          "optimisation apart. Coverage is the metric of ../shared/BENCHMARK.md at 1 s sampling, on the evaluation cloud. Ratios in "
          "parentheses are against the original implementation on a machine of this kind (BENCHMARK.md).",
          ""]
    md += table_one(results, args.runs)
    if notes:
        md += ["", "Run problems:"] + [f"- {n}" for n in notes]
    if ablation:
        md += ["", "## Ablation: Table II shape", "",
               "Computation to the coverage path (median of 3 runs) and coverage-path length (path.csv polyline) for no local refinement (NR), "
               "the full hierarchical planner (FC) and one global tour over all viewpoints (GO); the paper's figures beside. "
               "The modes share every stage before planning, so the planning stage's own ratio is shown too (not the issue's measure).", "",
               "| scene | NR ms / m | FC ms / m | GO ms / m | GO time / FC time | GO planning / FC planning (ms) | FC path / GO path | paper NR / FC / GO |",
               "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for scene, row in ablation.items():
            nr, fc, go = row["NR"], row["FC"], row["GO"]
            speed = f"{go[0] / fc[0]:.1f}x" if go[0] and fc[0] else "n/a"
            longer = f"{fc[1] / go[1]:.3f}" if go[1] and fc[1] else "n/a"
            planning = (f"{go[2] / fc[2]:.1f}x ({fmt(go[2])} / {fmt(fc[2])})"
                        if len(go) > 2 and go[2] and fc[2] else "n/a")
            p = PAPER_ABLATION[scene]
            md.append(f"| {scene} | {fmt(nr[0])} / {fmt(nr[1])} | {fmt(fc[0])} / {fmt(fc[1])} | {fmt(go[0])} / {fmt(go[1])} | {speed} | {planning} | {longer} | "
                      f"{p[0][0]}/{p[0][1]}, {p[1][0]}/{p[1][1]}, {p[2][0]}/{p[2][1]} |")
    md += targets_table(results)
    if multiview:
        md += multiview_table(multiview, results, all_reports)
    if scaling:
        md += ["", "## Scaling", "",
               "Christ (christ_full) tiled side by side along +y (tiles 10 m apart), and the sparse and dense clouds of the same scenes; "
               "one run each, computation to the coverage path from reading the cloud, viewpoints and the coverage path's length.", "",
               "| cloud | points | computation to path (ms) | SSD / map+vp / planning (ms) | viewpoints | coverage path (m) | vp coverage (%) |",
               "| --- | --- | --- | --- | --- | --- | --- |"]
        for label, r in scaling:
            mapvp = (get(r, "timings_ms.map") or 0) + (get(r, "timings_ms.viewpoints") or 0)
            md.append(f"| {label} | {get(r, 'counts.points')} | {fmt(to_path_ms(r))} | {fmt(get(r, 'timings_ms.decomposition'))} / {fmt(mapvp)} / "
                      f"{fmt(get(r, 'timings_ms.planning'))} | {get(r, 'counts.viewpoints')} | {fmt(get(r, 'planning.path_length_m'))} | "
                      f"{fmt(get(r, 'metrics.viewpoint_coverage'), 2)} |")
    if full:
        r = full.get("report", {})
        md += ["", "## Five million points", "",
               "MBS (mbs_full.pcd) densified to 5,000,000 points by jittered resampling of its surface (tests/pipeline/full_scale_test.cpp), "
               "planned by `fcplan plan` with the MBS preset in a child process, one run; peak memory is the child's ru_maxrss.", ""]
        if "error" in full:
            md.append(f"Failed: {' '.join(full['error'])}")
        else:
            md += ["| points | wall (s) | peak RSS (MB) | read / to path / eval (ms) | viewpoints | vp coverage (%) | traj. coverage (%) |",
                   "| --- | --- | --- | --- | --- | --- | --- |",
                   f"| {full['points']} | {full['wall_s']:.1f} | {full['peak_rss_mb']:.0f} | {fmt(get(r, 'timings_ms.read'))} / {fmt(to_path_ms(r))} / "
                   f"{fmt(get(r, 'timings_ms.eval'))} | {get(r, 'counts.viewpoints')} | {fmt(get(r, 'metrics.viewpoint_coverage'), 2)} | "
                   f"{fmt(get(r, 'metrics.trajectory_coverage'), 2)} |"]
    md.append("<!-- END planner benchmark -->")

    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump({"machine": machine(), "date": time.strftime("%Y-%m-%d"), "runs": args.runs, "scenes": results,
                   "multiview": {k: {n: v for n, v in r["k3"].items()} for k, r in multiview.items()},
                   "ablation": ablation, "notes": notes,
                   "scaling": [{"cloud": label, "points": get(r, "counts.points"), "to_path_ms": to_path_ms(r),
                                "viewpoints": get(r, "counts.viewpoints")} for label, r in scaling],
                   "full_scale": {k: v for k, v in (full or {}).items() if k != "report"}}, f, indent=1)
    write_section(args.markdown, "\n".join(md))
    print("\n".join(md))
    shutil.rmtree(tmp, ignore_errors=True)


def write_section(path, section):
    """Replaces the planner section of docs/benchmark.md, keeping the other sections."""
    text = open(path).read() if os.path.exists(path) else "# Benchmark\n\n"
    pattern = re.compile(r"<!-- BEGIN planner benchmark.*?<!-- END planner benchmark -->", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: section, text)
    else:
        head, sep, rest = text.partition("\n\n")
        text = head + sep + section + "\n\n" + rest
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text.rstrip() + "\n")


if __name__ == "__main__":
    main()
