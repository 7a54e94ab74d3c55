// Lines of sight on the occlusion grid (paper V-B): whether the segment eye -> point crosses no
// occupied voxel outside the 3x3x3 block around the point's voxel (line_of_sight of
// geometry/visibility.hpp, the coverage metric's test).
//
// The voxels are one sequence, that of traverse_segment: the merge of the three per-axis sequences
// of boundary crossings t_k(j) = t0_k + j dt_k, smallest first, ties to the lower axis (every
// crossing parameter computed by one expression, never accumulated). ForwardCursor walks it from
// the eye; BackwardCursor takes the same crossings largest first, ties to the higher axis, so it
// retraces the forward sequence exactly. Either can jump out of an axis-aligned box of free voxels
// in one step, landing exactly where the step-by-step walk would.
//
// line_of_sight_from_target, the walk the viewpoint stage uses, goes once from the point toward
// the eye: an occluder usually sits near the surface point (the surface itself seen at a grazing
// angle, the far side of a pipe). It reads the grid brick by brick, jumps the free boxes of
// SparseOccupancy, and ends where the rest of the segment lies in a ball around the eye known to
// hold no point (a viewpoint's clearance). The paper's walk from both ends gave the same answers
// for more instructions once the two cursors' state no longer fitted the registers
// (docs/benchmark.md, session 11). Thread safe for concurrent reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

// The boundary crossings of a segment a -> b on a voxel lattice (origin, resolution).
struct SegmentCrossings {
  Index3 first, last, step;
  double t0[3], dt[3];
  double rate[3];  // |d| in voxels: crossings per unit of t (1 / dt), for jump estimates
  int count[3];    // crossings along each axis
  int total;       // voxels visited = total + 1

  SegmentCrossings(const Vec3& origin, double resolution, const Vec3& a, const Vec3& b) {
    const Vec3 ga = (a - origin) / resolution, gb = (b - origin) / resolution;
    total = 0;
    for (int k = 0; k < 3; ++k) {
      first[k] = floor_int(ga[k]);
      last[k] = floor_int(gb[k]);
      const double d = gb[k] - ga[k], fa = first[k];
      step[k] = d > 0 ? 1 : (d < 0 ? -1 : 0);
      rate[k] = std::abs(d);
      dt[k] = step[k] != 0 ? 1.0 / rate[k] : 0.0;
      t0[k] = d > 0 ? (fa + 1.0 - ga[k]) * dt[k] : (ga[k] - fa) * dt[k];
      count[k] = std::abs(last[k] - first[k]);
      total += count[k];
    }
  }
  double t(int k, int j) const { return t0[k] + j * dt[k]; }
  // Whether crossing j of axis m comes before the crossing (t_e, k_e) in the walk's order.
  bool before(int m, int j, double t_e, int k_e) const {
    const double tj = t(m, j);
    return tj < t_e || (tj == t_e && m < k_e);
  }
  // The number of crossings of axis m that come before (t_e, k_e), given that it lies in
  // [lo, hi]: estimated from the rate, made exact by comparing with t(m, j) itself.
  int crossings_before(int m, int lo, int hi, double t_e, int k_e) const {
    const double estimate = std::clamp((t_e - t0[m]) * rate[m], lo - 1.0, hi + 1.0);
    int j = std::clamp(ceil_int(estimate), lo, hi);
    while (j > lo && !before(m, j - 1, t_e, k_e)) --j;
    while (j < hi && before(m, j, t_e, k_e)) ++j;
    return j;
  }
};

// Walks the voxel sequence from a toward b.
class ForwardCursor {
 public:
  explicit ForwardCursor(const SegmentCrossings& c) : c_(c), voxel_(c.first) {
    for (int k = 0; k < 3; ++k) next_[k] = c.count[k] > 0 ? c.t(k, 0) : kInf;
  }
  const Index3& voxel() const { return voxel_; }
  int index() const { return j_[0] + j_[1] + j_[2]; }  // position in the voxel sequence
  void advance() {
    int k = 0;
    if (next_[1] < next_[k]) k = 1;
    if (next_[2] < next_[k]) k = 2;
    voxel_[k] += c_.step[k];
    ++j_[k];
    next_[k] = j_[k] < c_.count[k] ? c_.t(k, j_[k]) : kInf;
  }
  // Jumps to the first voxel of the sequence outside the box [lo, hi] that holds the current
  // voxel (to the last voxel when the segment ends inside it). The crossing that leaves the box
  // is the least (t, axis) among each axis' leaving crossing; every crossing before it is applied,
  // as the step-by-step walk would.
  void skip_box(const Index3& lo, const Index3& hi) {
    int exit_k = -1, leave[3];
    double exit_t = kInf;
    for (int k = 0; k < 3; ++k) {
      leave[k] = j_[k] + (c_.step[k] > 0 ? hi[k] - voxel_[k] : voxel_[k] - lo[k]);
      if (c_.step[k] != 0 && leave[k] < c_.count[k] && next_[k] <= exit_t) {
        const double t = c_.t(k, leave[k]);
        if (t < exit_t) {
          exit_t = t;
          exit_k = k;
        }
      }
    }
    for (int m = 0; m < 3; ++m) {
      if (exit_k < 0) j_[m] = c_.count[m];
      else if (m == exit_k) j_[m] = leave[m] + 1;
      else if (c_.step[m] != 0) j_[m] = c_.crossings_before(m, j_[m], std::min(leave[m], c_.count[m]), exit_t, exit_k);
      voxel_[m] = c_.first[m] + c_.step[m] * j_[m];
      next_[m] = j_[m] < c_.count[m] ? c_.t(m, j_[m]) : kInf;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  const SegmentCrossings& c_;
  Index3 voxel_;
  int j_[3] = {0, 0, 0};
  double next_[3];
};

// Walks the same voxel sequence from b back toward a.
class BackwardCursor {
 public:
  explicit BackwardCursor(const SegmentCrossings& c) : c_(c), voxel_(c.last) {
    for (int k = 0; k < 3; ++k) {
      j_[k] = c.count[k];
      prev_[k] = j_[k] > 0 ? c.t(k, j_[k] - 1) : -kInf;
    }
  }
  const Index3& voxel() const { return voxel_; }
  int index() const { return j_[0] + j_[1] + j_[2]; }
  void retreat() {
    int k = 2;
    if (prev_[1] > prev_[k]) k = 1;
    if (prev_[0] > prev_[k]) k = 0;
    voxel_[k] -= c_.step[k];
    --j_[k];
    prev_[k] = j_[k] > 0 ? c_.t(k, j_[k] - 1) : -kInf;
  }
  // The mirror of ForwardCursor::skip_box: jumps to the last voxel of the sequence before the box
  // (to the first voxel when the segment starts inside it).
  void skip_box(const Index3& lo, const Index3& hi) {
    int exit_k = -1, leave[3];
    double exit_t = -kInf;
    for (int k = 2; k >= 0; --k) {
      leave[k] = j_[k] - 1 - (c_.step[k] > 0 ? voxel_[k] - lo[k] : hi[k] - voxel_[k]);
      if (c_.step[k] != 0 && leave[k] >= 0) {
        const double t = c_.t(k, leave[k]);
        if (t > exit_t) {
          exit_t = t;
          exit_k = k;
        }
      }
    }
    for (int m = 0; m < 3; ++m) {
      // Crossings kept: those before the leaving crossing (exit_t, exit_k) in the forward order.
      if (exit_k < 0) j_[m] = 0;
      else if (m == exit_k) j_[m] = leave[m];
      else if (c_.step[m] != 0) j_[m] = c_.crossings_before(m, std::max(0, leave[m] + 1), j_[m], exit_t, exit_k);
      voxel_[m] = c_.first[m] + c_.step[m] * j_[m];
      prev_[m] = j_[m] > 0 ? c_.t(m, j_[m] - 1) : -kInf;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  const SegmentCrossings& c_;
  Index3 voxel_;
  int j_[3];
  double prev_[3];
};

inline bool in_target_block(const Index3& v, const Index3& target) {
  return std::abs(v.x() - target.x()) <= 1 && std::abs(v.y() - target.y()) <= 1 && std::abs(v.z() - target.z()) <= 1;
}

// line_of_sight() walked one way, from the eye, voxel by voxel (the reference BiRC is checked
// against). `visits`, when given, is increased by the number of voxels looked up.
template <class Occupancy>
bool line_of_sight_one_way(const Occupancy& occ, const Vec3& eye, const Vec3& point, long long* visits = nullptr) {
  const SegmentCrossings c(occ.origin(), occ.resolution(), eye, point);
  ForwardCursor f(c);
  long long n = 0;
  bool clear = true;
  for (int i = 0; i <= c.total; ++i) {
    if (in_target_block(f.voxel(), c.last)) break;  // nothing occludes inside the target's block
    ++n;
    if (occ.get(f.voxel()) != 0) {
      clear = false;
      break;
    }
    if (i < c.total) f.advance();
  }
  if (visits) *visits += n;
  return clear;
}

// line_of_sight() walked once from the point toward the eye, through SparseOccupancy's bricks and
// free boxes. `eye_clear_m`: no cloud point lies within this distance of the eye (0: none known),
// so no voxel wholly within that distance less a voxel diagonal of it is occupied, and the walk
// ends there. The answer is the one-way walk's, voxel for voxel. `visits`, when given, is increased
// by the number of voxels and boxes looked up.
inline bool line_of_sight_from_target(const SparseOccupancy& occ, const Vec3& eye, const Vec3& point,
                                      double eye_clear_m = 0.0, long long* visits = nullptr) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const SegmentCrossings c(occ.origin(), occ.resolution(), eye, point);
  // The backward cursor, unrolled into locals: voxel, crossings still done per axis, the parameter
  // of the last of them (the next to undo).
  int v[3] = {c.last[0], c.last[1], c.last[2]};
  int j[3] = {c.count[0], c.count[1], c.count[2]};
  double prev[3];
  for (int k = 0; k < 3; ++k) prev[k] = j[k] > 0 ? c.t(k, j[k] - 1) : -kInf;
  int remaining = c.total;
  // Voxels met at a parameter at most t_free lie within the eye's clear ball.
  const double length = (point - eye).norm();
  const double reach = eye_clear_m - std::sqrt(3.0) * occ.resolution();
  const double t_free = reach > 0.0 && length > 0.0 ? reach / length * (1.0 - 1e-9) : -kInf;
  long long n = 0;
  const auto done = [&](bool clear) {
    if (visits) *visits += n;
    return clear;
  };
  // Undoes the last crossing (largest t, ties to the higher axis): its axis, and whether the rest
  // of the segment, before that crossing, lies in the eye's clear ball.
  bool in_ball = false;
  const auto retreat = [&]() -> int {
    int k = 2;
    if (prev[1] > prev[k]) k = 1;
    if (prev[0] > prev[k]) k = 0;
    in_ball = prev[k] <= t_free;
    v[k] -= c.step[k];
    const int left = --j[k];
    --remaining;
    prev[k] = left > 0 ? c.t(k, left - 1) : -kInf;
    return k;
  };
  // Out of the target's block: each coordinate moves monotonically away from the target's, so the
  // walk has left the block once one of them is 2 away.
  for (int away[3] = {0, 0, 0};;) {
    if (remaining == 0) return done(true);
    const int k = retreat();
    if (in_ball) return done(true);
    if (++away[k] == 2) break;
  }
  SparseOccupancy::BlockView view;
  for (;;) {
    ++n;
    occ.view(Index3(v[0], v[1], v[2]), view);
    if (view.bits != nullptr) {
      // Voxel by voxel until the walk leaves the brick.
      const std::uint64_t* bits = view.bits;
      for (;;) {
        if ((bits[v[2] & 7] >> (((v[1] & 7) << 3) | (v[0] & 7))) & 1u) return done(false);
        if (remaining == 0) return done(true);
        const int k = retreat();
        if (in_ball) return done(true);
        if (((v[k] + (c.step[k] > 0 ? 1 : 0)) & 7) == 0) break;  // crossed the brick's face
        ++n;
      }
      continue;
    }
    // Out of the free box in one jump (BackwardCursor::skip_box): the crossing that leaves it is
    // the largest (t, axis) among each axis' leaving crossing; the other axes keep the crossings
    // that come before it.
    const Index3& lo = view.free_lo;
    const Index3& hi = view.free_hi;
    int e = -1, leave[3];
    double te = -kInf;
    for (int k = 2; k >= 0; --k) {
      leave[k] = c.step[k] > 0 ? lo[k] - c.first[k] - 1 : (c.step[k] < 0 ? c.first[k] - hi[k] - 1 : -1);
      if (leave[k] >= 0) {
        const double t = c.t(k, leave[k]);
        if (t > te) {
          te = t;
          e = k;
        }
      }
    }
    if (e < 0 || te <= t_free) return done(true);  // the eye is in the box, or the rest is in its clear ball
    for (int m = 0; m < 3; ++m) {
      int q = 0;
      if (m == e) {
        q = leave[m];
      } else if (c.step[m] != 0) {
        const int lo_j = std::max(0, leave[m] + 1), hi_j = j[m];
        q = std::clamp(ceil_int(std::clamp((te - c.t0[m]) * c.rate[m], lo_j - 1.0, hi_j + 1.0)), lo_j, hi_j);
        while (q > lo_j && !c.before(m, q - 1, te, e)) --q;
        while (q < hi_j && c.before(m, q, te, e)) ++q;
      }
      remaining += q - j[m];
      j[m] = q;
      v[m] = c.first[m] + c.step[m] * q;
      prev[m] = q > 0 ? c.t(m, q - 1) : -kInf;
    }
  }
}

}  // namespace fcplan
