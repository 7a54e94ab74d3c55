// The flight along the trajectory: the pose at any time, and the coverage reached by then.

function upperBound(sorted, x) {
  let lo = 0, hi = sorted.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (sorted[mid] <= x) lo = mid + 1; else hi = mid;
  }
  return lo;
}

function wrapAngle(a) {
  return a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
}

// Percent of the cloud seen by time t; `firstSeen` per cloud point (+inf = never, null = unknown).
class Coverage {
  constructor(firstSeen, pointCount) {
    this.pointCount = pointCount;
    this.known = !!firstSeen && pointCount > 0;
    this.seenTimes = this.known ? Float32Array.from(firstSeen.filter(Number.isFinite)).sort() : new Float32Array(0);
  }

  coverageAt(t) {
    if (!this.known) return null;
    return (100 * upperBound(this.seenTimes, t)) / this.pointCount;
  }
}

export class Flight extends Coverage {
  constructor(trajectory, firstSeen, pointCount) {
    super(firstSeen, pointCount);
    this.tr = trajectory;
    this.count = trajectory.t.length;
    this.start = this.count ? trajectory.t[0] : 0;
    this.end = this.count ? trajectory.t[this.count - 1] : 0;
  }

  get duration() { return this.end - this.start; }

  // The pose at time t, linear between samples (yaw the short way round).
  poseAt(t) {
    const { tr, count } = this;
    if (count === 0) return null;
    const k = Math.min(count - 1, Math.max(1, upperBound(tr.t, t)));
    const t0 = tr.t[k - 1], t1 = tr.t[k];
    const f = t1 > t0 ? Math.min(1, Math.max(0, (t - t0) / (t1 - t0))) : 0;
    const lerp = (a, b) => a + (b - a) * f;
    const p = tr.positions;
    return {
      x: lerp(p[3 * k - 3], p[3 * k]), y: lerp(p[3 * k - 2], p[3 * k + 1]), z: lerp(p[3 * k - 1], p[3 * k + 2]),
      pitch: lerp(tr.pitch[k - 1], tr.pitch[k]),
      yaw: tr.yaw[k - 1] + f * wrapAngle(tr.yaw[k] - tr.yaw[k - 1]),
      speed: lerp(tr.speed[k - 1], tr.speed[k]),
      segment: k - 1 + (f >= 1 ? 1 : 0),  // trajectory segments completed by time t
    };
  }
}

// Several sorties on one timeline, from the first take-off to the last landing: each drone is in
// the air from its sortie's first sample to its last.
export class Fleet extends Coverage {
  constructor(sorties, firstSeen, pointCount) {
    super(firstSeen, pointCount);
    this.flights = sorties.map((s) => new Flight(s.trajectory, null, 0));
    const flown = this.flights.filter((f) => f.count > 0);
    this.count = flown.reduce((n, f) => n + f.count, 0);
    this.start = flown.length ? Math.min(...flown.map((f) => f.start)) : 0;
    this.end = flown.length ? Math.max(...flown.map((f) => f.end)) : 0;
  }

  get duration() { return this.end - this.start; }

  // Per sortie, its pose at time t, or null while it is on the ground.
  posesAt(t) {
    return this.flights.map((f) => (f.count > 0 && t >= f.start && t <= f.end ? f.poseAt(t) : null));
  }

  // The first sortie in the air at time t (the page's handle reports one pose).
  poseAt(t) {
    return this.posesAt(t).find((p) => p !== null) ?? null;
  }
}
