#!/usr/bin/env python3
"""Independent check of a plan's flight against its airspace (issue 21's targets).

Reads PLAN/config.yaml (the airspace and the start, in the cloud's input frame) and PLAN/trajectory.csv,
and measures, with geometry of its own (not the library's), how close each trajectory sample comes to
each limit: a keep-out box or prism grown by the drone radius, the fence shrunk by it, the ceiling
less it. Prints one line per limit and exits 1 when any sample breaks one.

    scripts/airspace_check.py PLAN [--radius R] [--substeps N]

--substeps N also checks N - 1 points on the straight line between consecutive samples.
"""
import argparse
import csv
import math
import sys

import yaml


def seg_dist(px, py, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / l2))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def inside(poly, x, y):
    n, c = len(poly), False
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            c = not c
    return c


def edge_dist(poly, x, y):
    n = len(poly)
    return min(seg_dist(x, y, *poly[i], *poly[(i + 1) % n]) for i in range(n))


def box_dist(b, p):
    """Distance from p to the box, 0 inside."""
    d = [max(b[k] - p[k], 0.0, p[k] - b[k + 3]) for k in range(3)]
    return math.sqrt(sum(v * v for v in d))


def prism_dist(poly, lo, hi, p):
    h = 0.0 if inside(poly, p[0], p[1]) else edge_dist(poly, p[0], p[1])
    v = max(lo - p[2], 0.0, p[2] - hi)
    return math.hypot(h, v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("plan")
    ap.add_argument("--radius", type=float, help="drone radius (default: scene.drone_radius_m of the plan)")
    ap.add_argument("--substeps", type=int, default=4)
    a = ap.parse_args()
    cfg = yaml.safe_load(open(f"{a.plan}/config.yaml"))
    air = cfg.get("airspace") or {}
    r = a.radius if a.radius is not None else float(cfg["scene"]["drone_radius_m"])
    home_z = float(cfg["scene"]["start_m"][2])
    rows = [[float(v) for v in row[1:4]] for row in list(csv.reader(open(f"{a.plan}/trajectory.csv")))[1:]]
    pts = []
    for i, p in enumerate(rows):
        if i == 0:
            pts.append(p)
            continue
        q = rows[i - 1]
        for k in range(1, a.substeps + 1):
            s = k / a.substeps
            pts.append([q[j] + s * (p[j] - q[j]) for j in range(3)])
    limits = []  # (name, margin function: distance allowed beyond r, positive when allowed)
    for i, b in enumerate(air.get("keep_out_boxes_m") or []):
        limits.append((f"keep_out_boxes_m[{i}]", lambda p, b=b: box_dist(b, p)))
    for i, pr in enumerate(air.get("keep_out_prisms") or []):
        poly = [tuple(v) for v in pr["polygon"][:-1]]
        limits.append((f"keep_out_prisms[{i}]", lambda p, poly=poly, pr=pr: prism_dist(poly, pr["floor_m"], pr["ceiling_m"], p)))
    fence = air.get("fence_m") or []
    if fence:
        poly = [tuple(v) for v in fence[:-1]]
        limits.append(("fence_m", lambda p, poly=poly: edge_dist(poly, p[0], p[1]) if inside(poly, p[0], p[1]) else 0.0))
    if air.get("ceiling_m") is not None:
        top = home_z + float(air["ceiling_m"])
        limits.append(("ceiling_m", lambda p, top=top: max(top - p[2], 0.0)))
    if not limits:
        print("no airspace in the plan's config.yaml")
        return 0
    broken = 0
    print(f"{len(rows)} trajectory samples, {len(pts)} points checked, drone radius {r} m")
    for name, margin in limits:
        m = [margin(p) for p in pts]
        low = min(range(len(m)), key=m.__getitem__)
        bad = sum(1 for v in m if v < r)
        broken += bad
        print(f"{name}: min distance {m[low]:.3f} m at ({pts[low][0]:.2f}, {pts[low][1]:.2f}, {pts[low][2]:.2f}); "
              f"{bad} points closer than the drone radius")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
