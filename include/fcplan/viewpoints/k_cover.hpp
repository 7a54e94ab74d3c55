// Multi-view coverage (capture.min_views, capture.min_triangulation_deg): a target point counts as
// covered once K views see it and two of them differ in viewing direction by at least the angle, so
// that photogrammetry can triangulate it. The greedy K-cover picks views (candidate poses with the
// targets each sees) until every target that the candidates can cover is covered, starting from the
// views the targets already have (the photos taken between viewpoints, say).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "fcplan/core/types.hpp"

namespace fcplan {

struct MultiViewRule {
  int k = 1;                   // views a target needs
  double min_angle_deg = 0.0;  // between two of them (0: no angle rule; none either when k < 2)
  bool angle_applies() const { return k >= 2 && min_angle_deg > 0.0; }
};

// The views a target has so far: how many, whether the angle rule holds, and (until it holds) the
// directions they see it from, to test a new view against.
struct TargetViews {
  static constexpr int kKeptDirections = 16;  // past these, a new view is tested against the first 16
  int count = 0;
  bool angle_met = false;
  std::vector<Vec3> directions;  // unit vectors, target to eye

  // Views still missing, and one more while the angle rule is unmet: 0 exactly when covered.
  int deficit(const MultiViewRule& rule) const;
  // What deficit() would be after a view from `direction` (unit, target to eye).
  int deficit_with(const Vec3& direction, const MultiViewRule& rule) const;
  void add(const Vec3& direction, const MultiViewRule& rule);
};

// The direction a view from `eye` sees `target` from: the unit vector target -> eye.
inline Vec3 view_direction(const Vec3& target, const Vec3& eye) {
  const Vec3 d = eye - target;
  const double n = d.norm();
  return n > 0.0 ? Vec3(d / n) : Vec3::UnitZ();
}

struct KCoverProblem {
  MultiViewRule rule;
  std::vector<Vec3> targets;
  std::vector<std::uint32_t> weight;  // per target (cloud points it stands for); empty: 1 each
  std::vector<TargetViews> prior;     // per target, the views it has already; empty: none
};

struct KCoverCandidate {
  Vec3 eye = Vec3::Zero();
  std::vector<std::uint32_t> sees;  // the targets seen from eye, ascending
};

// Greedy weighted K-cover: repeatedly the candidate whose views lower the targets' weighted deficit
// most (ties: the lower index), until none lowers it by `min_gain`; then, from the last pick back,
// a pick is dropped when the others keep every target it sees as covered as they leave it.
// `excludes(i, out)`, when given, marks in `out` the candidates that picking i rules out (photos
// too close in time to i). The angle rule makes a view's worth able to grow as others are picked
// (a new direction can pair with it), so the lazy evaluation is exact only for the count:
// a candidate whose stale key falls below the top is re-evaluated when it is back at the top.
// Returns candidate indices in pick order.
std::vector<int> greedy_k_cover(const KCoverProblem& problem, const std::vector<KCoverCandidate>& candidates,
                                const std::function<void(int, std::vector<char>&)>& excludes = {},
                                std::uint64_t min_gain = 1);

// The targets' views after the prior ones and those of `chosen` candidates.
std::vector<TargetViews> views_after(const KCoverProblem& problem, const std::vector<KCoverCandidate>& candidates,
                                     const std::vector<int>& chosen);

}  // namespace fcplan
