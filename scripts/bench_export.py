#!/usr/bin/env python3
"""Flying the plans (issue 26): the three scenes with their presets, and a tall tower planned with
the derived defaults (issue 26, item 6), exported with --origin 47.3977,8.5456,488 in follow mode
(PX4, ArduPilot, DJI WPML) and in path mode (PX4, DJI). Reads each export's mission_check.json and
writes the "Flying the plans" section of docs/benchmark.md (other sections are kept). The figures
are the exporter's own (items, the vehicle model's estimate), deterministic: no timing here.
tests/io/mission_presets_test.cpp reads the same missions back and checks the targets.

  scripts/bench_export.py [--build build] [--plans DIR] [--markdown docs/benchmark.md]
"""
import argparse
import json
import math
import os
import re
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("FCPLAN_SHARED", os.path.join(ROOT, "..", "shared"))
ORIGIN = "47.3977,8.5456,488"
SCENES = [("pipe", "pipe.pcd", "pipe.yaml"), ("christ", "christ_full.pcd", "christ.yaml"),
          ("mbs", "mbs_full.pcd", "mbs.yaml")]
BEGIN, END = "<!-- BEGIN mission export", "<!-- END mission export -->"


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def tower_cloud(path, height=108.0, radius=3.0, spacing=0.4):
    """A mast with two arms at 80 % of its height (the shape of `fcplan demo`'s tower, 4.5 x as tall)."""
    def tube(a, b, r, caps):
        ax = [b[i] - a[i] for i in range(3)]
        length = math.sqrt(sum(x * x for x in ax))
        u = [x / length for x in ax]
        t = [1, 0, 0] if abs(u[0]) < 0.9 else [0, 1, 0]
        v = [u[1] * t[2] - u[2] * t[1], u[2] * t[0] - u[0] * t[2], u[0] * t[1] - u[1] * t[0]]
        n = math.sqrt(sum(x * x for x in v))
        v = [x / n for x in v]
        w = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        out = []
        nz, nt = int(length / spacing) + 1, int(2 * math.pi * r / spacing) + 1
        for i in range(nz + 1):
            for k in range(nt):
                th = 2 * math.pi * k / nt
                out.append([a[j] + u[j] * length * i / nz + r * (math.cos(th) * v[j] + math.sin(th) * w[j]) for j in range(3)])
        for c in caps:
            for ir in range(1, int(r / spacing) + 1):
                rr = r * ir / int(r / spacing)
                m = int(2 * math.pi * rr / spacing) + 1
                for k in range(m):
                    th = 2 * math.pi * k / m
                    out.append([c[j] + rr * (math.cos(th) * v[j] + math.sin(th) * w[j]) for j in range(3)])
        return out
    arm_z, arm_len, arm_r = 0.8 * height, 0.4 * height, 0.6 * radius
    mast = tube([0, 0, 0], [0, 0, height], radius, [[0, 0, 0], [0, 0, height]])
    arms = tube([0, 0, arm_z], [arm_len, 0, arm_z], arm_r, [[arm_len, 0, arm_z]]) + \
        tube([0, 0, arm_z], [-arm_len, 0, arm_z], arm_r, [[-arm_len, 0, arm_z]])
    inside_arm = lambda p: abs(p[0]) < arm_len and math.hypot(p[1], p[2] - arm_z) < arm_r - 1e-6
    inside_mast = lambda p: math.hypot(p[0], p[1]) < radius - 1e-6 and 0 < p[2] < height
    with open(path, "w") as f:
        for p in [p for p in mast if not inside_arm(p)] + [p for p in arms if not inside_mast(p)]:
            f.write("%.4f %.4f %.4f\n" % tuple(p))


def exports(fcplan, plan, cloud, work):
    """Every export of the plan folder; returns {name: mission_check.json}."""
    base = [fcplan, "-q", "export", plan, "--origin", ORIGIN, "--no-setpoints", "--cloud", cloud]
    out = {}
    for name, args, sub in [("follow", ["--format", "qgc,wpml"], None),
                            ("follow_ardupilot", ["--format", "qgc", "--autopilot", "ardupilot"], "ardupilot/mission.plan"),
                            ("path", ["--format", "qgc", "--follow", "path"], "path/mission.plan"),
                            ("path_wpml", ["--format", "wpml", "--follow", "path"], "path-wpml/mission.kmz")]:
        extra = []
        if sub:
            os.makedirs(os.path.join(work, os.path.dirname(sub)), exist_ok=True)
            extra = ["--out", os.path.join(work, sub)]
        run(base + args + extra)
        check = os.path.join(work, os.path.dirname(sub), "mission_check.json") if sub else os.path.join(plan, "mission_check.json")
        with open(check) as f:
            out[name] = json.load(f)
    return out


def export_of(check, fmt):
    return next(e for e in check["exports"] if e["format"] == fmt)


def items(e):
    return "%d (%d parts)" % (e["items"], e["parts"]) if e["parts"] > 1 else "%d" % e["items"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--plans", help="folder with the presets' plan folders pipe/ christ/ mbs/ (planned here if missing)")
    ap.add_argument("--markdown", default=os.path.join(ROOT, "docs", "benchmark.md"))
    args = ap.parse_args()
    fcplan = os.path.join(ROOT, args.build, "fcplan")
    work = tempfile.mkdtemp(prefix="fcplan-bench-export-", dir=os.environ.get("TMPDIR"))
    rows, targets = [], []
    scenes = [(n, os.path.join(SHARED, "scenes", c), os.path.join(ROOT, "configs", p)) for n, c, p in SCENES]
    tower = os.path.join(work, "tower108.xyz")
    tower_cloud(tower)
    scenes.append(("tower 108 m (derived defaults)", tower, None))
    for name, cloud, preset in scenes:
        key = name.split()[0]
        plan = os.path.join(args.plans, key) if args.plans and os.path.isdir(os.path.join(args.plans, key)) else None
        if plan is None:
            plan = os.path.join(work, key)
            run([fcplan, "-q", "plan", cloud] + (["-c", preset] if preset else []) + ["--out", plan, "--no-view"])
        scene_work = os.path.join(work, key + "-exports")
        os.makedirs(scene_work, exist_ok=True)
        c = exports(fcplan, plan, cloud, scene_work)
        trajectory = c["follow"]["trajectory_execution_time_s"]
        est = lambda check, fmt: export_of(check, fmt)["estimated_flight_without_takeoff_landing_s"]
        follow = {"PX4": est(c["follow"], "qgc"), "ArduPilot": est(c["follow_ardupilot"], "qgc"),
                  "DJI": est(c["follow"], "wpml")}
        path = {"PX4": est(c["path"], "qgc"), "ArduPilot": est(c["path"], "qgc"), "DJI": est(c["path_wpml"], "wpml")}
        gimbal = sum(w["code"] == "gimbal_range" for w in export_of(c["follow"], "qgc")["warnings"])
        runs = c["follow"]["follow"]["runs"]
        aim = "%.1f / %.1f" % (runs["pitch_error_deg"]["p95"], runs["heading_error_deg"]["p95"]) if runs["photos"] else "-"
        rows.append("| %s | %.1f | %s | %s | %s / %s / %d | %.2f | %d (%d) | %s | %d |" % (
            name, trajectory,
            " / ".join("%.0f (%.2fx)" % (follow[k], follow[k] / trajectory) for k in follow),
            " / ".join("%.0f" % path[k] for k in ("PX4", "DJI")),
            items(export_of(c["follow"], "qgc")), items(export_of(c["follow_ardupilot"], "qgc")),
            export_of(c["follow"], "wpml")["items"], c["follow"]["follow"]["min_leg_clearance_m"],
            c["follow"]["photos"], runs["photos"], aim, gimbal))
        for k in follow:
            ratio, saving = follow[k] / trajectory, 1.0 - follow[k] / path[k]
            targets.append("%s %s: %.3f x %s, %.0f %% shorter than path mode %s" % (
                name, k, ratio, "✓" if ratio <= 1.10 else "✗ (> 1.10)", 100 * saving,
                "✓" if saving >= 0.25 else "✗ (< 25 %)"))
        if preset is None:
            px4 = export_of(c["follow"], "qgc")
            targets.append("%s: PX4 follow mode in %s items (limit %d) %s, %d gimbal clamps %s" % (
                name, items(px4), px4["max_items"], "✓" if px4["parts"] == 1 else "✗ (split)", gimbal,
                "✓" if gimbal == 0 else "✗"))
    md = [BEGIN + " (written by scripts/bench_export.py; edit the script, not this part) -->",
          "## Flying the plans (issue 26)", "",
          "Date: %s. fcplan 0.1.0 (`%s`). Each plan (the presets' `fcplan plan` as in the table above; the tower "
          "planned with no preset) exported with `--origin %s`: follow mode (the default) for PX4, ArduPilot and "
          "DJI WPML, path mode for PX4 and DJI. Estimates are `estimated_flight_without_takeoff_landing_s` of "
          "mission_check.json (the vehicle model of docs/flight-export.md: the plan's limits, a_max and j_max "
          "included), in seconds, against the trajectory's execution time; items are what the QGC plan holds "
          "(mission items; parts when split to fit PX4's 500 or ArduPilot's 700) and the KMZ's waypoints. "
          "Clearance: the legs' smallest distance to the cloud (the exporter's figure; "
          "tests/io/mission_presets_test.cpp reads the missions back and checks it against the evaluation cloud). "
          "Photos: photos.csv's, in brackets those the camera's interval runs take between waypoint photos; aim: "
          "mission_check.json `follow.runs`, the 95th percentile of how far the even turn between aim points lies "
          "from a run photo's planned pitch / heading (deg, `--aim-tolerance` 10)." % (
              time.strftime("%Y-%m-%d"), args.build, ORIGIN), "",
          "| scene | trajectory (s) | follow estimate PX4 / ArduPilot / DJI (s) | path estimate PX4 / DJI (s) | "
          "items PX4 / ArduPilot / DJI | min leg clearance (m) | photos (by runs) | run aim p95 pitch / heading (deg) | gimbal clamps |",
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"] + rows + ["", "Targets: " + "; ".join(targets) + ".", END]
    section = "\n".join(md)
    text = open(args.markdown).read() if os.path.exists(args.markdown) else "# Benchmark\n\n"
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: section, text)
    else:
        marker = "## Scaling"
        text = text.replace(marker, section + "\n\n" + marker, 1) if marker in text else text.rstrip() + "\n\n" + section
    with open(args.markdown, "w") as f:
        f.write(text.rstrip() + "\n")
    print(section)


if __name__ == "__main__":
    main()
