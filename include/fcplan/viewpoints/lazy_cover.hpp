// Greedy weighted set cover over candidate poses whose visible sets are computed only when the
// greedy needs them ("lazier than lazy" greedy). Each candidate carries a key: until evaluated, an
// upper bound of what it adds (the uncovered points in its frustum and range, occlusion not
// tested, cheap); once evaluated, its exact gain. Keys only fall as coverage grows, so a candidate
// whose key is fresh and tops every other key is the true best (with a tolerance: within that share
// of the best). Exact evaluations test only the
// units still uncovered, which is all any later gain can use.
//
// Work is done in batches of a fixed size from the top of the heap, in parallel (oneTBB); batch
// composition depends only on the heap, so results never depend on the thread count.
#pragma once

#include <cstdint>
#include <queue>
#include <vector>

#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {

class LazyCover {
 public:
  // `tolerance`: a candidate is taken once no other's key exceeds its exact gain by more than this
  // share (0: the exact greedy choice; a few percent spare most bound refreshes).
  explicit LazyCover(const VisibilityModel& visibility, double tolerance = 0.0, int batch = 16);

  // Adds candidates (pose, subspace), their keys bounded against what is covered now.
  void add(const std::vector<Pose>& poses, const std::vector<int>& subspaces);
  // Picks greedily while the best candidate adds at least `min_gain` points, until `stop_points`
  // points are covered.
  void run(std::uint64_t min_gain, std::uint64_t stop_points = ~std::uint64_t{0});
  // Drops, from the last pick back, picks whose credited units other picks also see. Ends the
  // cover: add() and run() are not to be called after it.
  void prune();

  std::size_t size() const { return pool_.size(); }
  const Candidate& candidate(int i) const { return pool_[i]; }
  const std::vector<int>& picks() const { return picks_; }
  // Per pick: the units it covered first (the greedy's credit).
  const std::vector<UnitSet>& credited() const { return credited_; }
  const std::vector<char>& covered() const { return covered_; }
  // Per pick made (before any pruning), the points it added: the greedy's coverage curve.
  const std::vector<std::uint64_t>& gains() const { return gains_; }
  std::uint64_t covered_points() const { return covered_points_; }
  int evaluations() const { return evaluations_; }
  int bound_refreshes() const { return refreshes_; }

 private:
  struct Key {
    std::uint64_t value;
    int index;
    bool operator<(const Key& o) const { return value != o.value ? value < o.value : index > o.index; }
  };
  std::uint64_t gain(int i) const;
  // The bound of unevaluated candidate i now: its stored bound less the in-view points of the
  // units covered since it was computed (picks' credits, culled by their boxes), or a full
  // recount when many units were covered since.
  std::uint64_t refreshed_bound(int i) const;
  void push(int i, std::uint64_t value);
  void pick(int i);

  const VisibilityModel& visibility_;
  const SurfaceUnits& units_;
  double tolerance_;
  int batch_;
  std::vector<Candidate> pool_;
  std::vector<char> evaluated_;
  std::vector<char> picked_;
  std::vector<std::size_t> stamp_;  // picks made when the key was computed
  std::vector<std::uint64_t> key_;  // the key pushed last
  std::priority_queue<Key> heap_;
  std::vector<int> picks_;
  std::vector<UnitSet> credited_;
  std::vector<Aabb> credit_box_;              // per pick: bounds of its credited units
  std::vector<std::size_t> credit_before_;    // per pick + 1: units credited before it
  std::vector<std::uint64_t> gains_;
  std::vector<char> covered_;
  std::vector<double> uncovered_weight_;  // per unit: its points, 0 once covered
  WeightedPoints credit_points_;          // the credited units of every pick, pick by pick
  std::uint64_t covered_points_ = 0;
  int evaluations_ = 0, refreshes_ = 0;
};

}  // namespace fcplan
