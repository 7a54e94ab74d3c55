// Bidirectional ray casting (BiRC, paper V-B): the occlusion test of geometry/visibility.hpp
// (line_of_sight: the segment eye -> point crosses no occupied voxel outside the 3x3x3 block around
// the point's voxel), with the segment's voxels visited from both ends toward the middle. An
// occluder near either end then stops the walk early; in coverage queries the occluder usually
// sits near the surface point (the surface itself seen at a grazing angle, the far side of a pipe).
//
// Both directions walk one and the same voxel sequence, that of traverse_segment: the merge of the
// three per-axis sequences of boundary crossings t_k(j) = t0_k + j dt_k, smallest first, ties to
// the lower axis. The backward cursor takes the same crossings largest first, ties to the higher
// axis, so it retraces the forward sequence exactly (every crossing parameter is computed by one
// expression, never accumulated). Either cursor can also jump out of an axis-aligned box of free
// voxels in one step, landing exactly where the step-by-step walk would.
//
// `Occupancy` is any grid with origin(), resolution() and get(const Index3&) (VoxelGrid,
// SparseOccupancy); one with block views (SparseOccupancy::view) lets the walks jump. Thread safe for
// concurrent reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

// floor(x) and ceil(x) for |x| < 2^31, through an integer conversion: the baseline x86-64 has no
// rounding instruction, and std::floor / std::ceil cost a library sequence each (a walk makes
// six floors and up to a few ceils).
inline int floor_int(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
inline int ceil_int(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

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

// line_of_sight() walked from both ends toward the middle (BiRC). The backward walk first steps
// out of the target's 3x3x3 block, whose voxels never occlude; they are a suffix of the sequence
// (each coordinate moves monotonically to the target's), so the forward walk never meets them.
// Then the two walks alternate, one voxel or one free box each; the answer is the same as the
// one-way walk's, voxel for voxel.
// An occupancy that can hand out the free box around a voxel (SparseOccupancy's BlockView). The
// type requirement comes first: without it clang rejects the parameter's type outright instead of
// the concept being false.
template <class Occupancy>
concept HasBlockView = requires { typename Occupancy::BlockView; } &&
                       requires(const Occupancy& o, const Index3& i, typename Occupancy::BlockView& w) { o.view(i, w); };

template <class Occupancy>
bool line_of_sight_bidirectional(const Occupancy& occ, const Vec3& eye, const Vec3& point,
                                 long long* visits = nullptr) {
  constexpr bool kBlocks = HasBlockView<Occupancy>;
  struct NoView {};
  using View = decltype([] {
    if constexpr (kBlocks) return typename Occupancy::BlockView{};
    else return NoView{};
  }());
  // 1 occupied; 0 free; 2 free and so is the view's box around it (the walk jumps across it).
  const auto probe = [&occ](const Index3& v, View& view) -> int {
    if constexpr (kBlocks) {
      if (!view.holds(v)) occ.view(v, view);
      return view.bits ? (view.occupied(v) ? 1 : 0) : 2;
    } else {
      return occ.get(v) != 0 ? 1 : 0;
    }
  };
  const SegmentCrossings c(occ.origin(), occ.resolution(), eye, point);
  ForwardCursor f(c);
  BackwardCursor b(c);
  View front_view{}, back_view{};
  int lo = 0, hi = c.total;  // sequence indices still to check: [lo, hi]
  while (hi >= 0 && in_target_block(b.voxel(), c.last)) {
    if (--hi >= 0) b.retreat();
  }
  long long n = 0;
  bool clear = true;
  while (lo <= hi) {
    ++n;
    const int front = probe(f.voxel(), front_view);
    if (front == 1) {
      clear = false;
      break;
    }
    if constexpr (kBlocks) {
      if (front == 2) {
        f.skip_box(front_view.free_lo, front_view.free_hi);
        lo = f.index();
      }
    }
    if (front == 0 && ++lo <= hi) f.advance();
    if (lo > hi) break;
    ++n;
    const int back = probe(b.voxel(), back_view);
    if (back == 1) {
      clear = false;
      break;
    }
    if constexpr (kBlocks) {
      if (back == 2) {
        b.skip_box(back_view.free_lo, back_view.free_hi);
        hi = b.index();
      }
    }
    if (back == 0 && lo <= --hi) b.retreat();
  }
  if (visits) *visits += n;
  return clear;
}

// The coverage metric's "seen" (geometry/visibility.hpp sees()) with the occlusion test by BiRC.
template <class Occupancy>
bool sees_bidirectional(const Camera& camera, const CameraFrame& frame, const Vec3& eye, const Occupancy& occ,
                        const Vec3& point) {
  return camera.in_frustum(frame, eye, point) && line_of_sight_bidirectional(occ, eye, point);
}

}  // namespace fcplan
