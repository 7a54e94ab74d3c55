// Internal: the steps of plan_coverage_path (planner.cpp), one file each.
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/planning/leg_cache.hpp"
#include "fcplan/planning/planner.hpp"
#include "fcplan/planning/tsp/tsp.hpp"

namespace fcplan::planning_steps {

// One subspace of the global sequence with its boundary viewpoints (eq. 6-7).
struct SubspaceTask {
  int subspace = 0;
  std::vector<int> viewpoints;  // indices into the input list, ascending
  int first = -1;               // the start viewpoint
  int last = -1;                // the end viewpoint; -1 = free (the last subspace of an open flight)
};

// Global sequence planning and local boundary selection: the subspaces in visiting order, from a
// tour over [start, centroids] (closed when `closed`, else open with a free end).
std::vector<SubspaceTask> global_sequence(const std::vector<Viewpoint>& viewpoints, const Vec3& start_m,
                                          bool closed, const tsp::SolverOptions& options);

// The pairs among `stops` (each unordered pair once), and the legs of a flight through them.
LegCache::Pairs all_pairs(const std::vector<int>& stops);
LegCache::Pairs legs_of(const std::vector<int>& stops);

// The open path through a subspace's viewpoints from `first` to `last` (or a free end), by the
// cached costs (all pairs checked); the viewpoint ids in flight order.
// `previous` (viewpoint ids; may be empty): a path over the same viewpoints to start from.
std::vector<int> local_path(const SubspaceTask& task, const LegCache& legs, const tsp::SolverOptions& options,
                            const std::vector<int>& previous = {});

// One tour over `stops` from stops[0] (closed: back to it), by the cached costs; the stops in
// flight order, starting with stops[0] (a closed tour does not repeat it).
std::vector<int> tour_over(const std::vector<int>& stops, bool closed, const LegCache& legs,
                           const tsp::SolverOptions& options, const std::vector<int>& previous = {});

// Junction refinement (Algorithm 2) on the flight `stops` (stops[0] the start; when `fixed_end`
// the last stop stays too; every leg of the flight exact). Pairs it needs go through `legs`;
// `search_ms` receives their time.
void refine_junctions(std::vector<int>& stops, bool fixed_end, const std::vector<Viewpoint>& viewpoints,
                      const Skeleton& skeleton, LegCache& legs, const PlanningConfig& config, std::uint64_t seed,
                      PlanningStats& stats, double& search_ms);

// The position of each viewpoint id in `stops` (-1 where absent), and a kd-tree over the viewpoints'
// positions (index = viewpoint id): the set-up of both flight improvements (refinement.cpp).
std::vector<int> positions_in(const std::vector<int>& stops, std::size_t viewpoint_count);
KdTree viewpoint_tree(const std::vector<Viewpoint>& viewpoints);

// 2-opt on a flight (refinement.cpp): reversing stops[a+1 .. b] (a + 2 <= b) turns the edges
// (s[a], s[a+1]) and (s[b], s[b+1]) into (s[a], s[b]) and (s[a+1], s[b+1]); past a free end
// (b + 1 == stops.size()) there is no second edge. The pairs it adds must be known to `legs`.
struct MoveDelta {
  double cost_s = 0.0, length_m = 0.0;
  // What Algorithm 2 accepts: the cost drops and the length does not grow.
  bool accepted() const { return cost_s < -1e-9 && length_m <= 1e-9; }
};
LegCache::Pairs reversal_pairs(const std::vector<int>& stops, int a, int b);
MoveDelta reversal_delta(const std::vector<int>& stops, int a, int b, const LegCache& legs);
// Reverses stops[a+1 .. b] and updates `pos` (the position of each viewpoint id in `stops`).
void apply_reversal(std::vector<int>& stops, std::vector<int>& pos, int a, int b);
// Runs A* for those of `pairs` whose cost is still a lower bound, timed into `search_ms`; false
// when there were none (the costs already were exact).
bool search_bounded(const LegCache::Pairs& pairs, LegCache& legs, double& search_ms);

// Seam polishing (seam_polish.cpp): 2-opt over the whole flight with the `neighbours` nearest
// viewpoints of each stop as candidates, until a pass finds no move or `max_passes` ran. Same
// conventions as refine_junctions.
void polish_seams(std::vector<int>& stops, bool fixed_end, const std::vector<Viewpoint>& viewpoints, LegCache& legs,
                  int neighbours, int max_passes, bool lazy, PlanningStats& stats, double& search_ms);

// The flight's cost (eq. 8) and length over consecutive stops.
double flight_cost(const std::vector<int>& stops, const LegCache& legs);
double flight_length(const std::vector<int>& stops, const LegCache& legs);

// A seed for sub-problem k derived from the config's seed.
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + k + 1;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  return x ^ (x >> 29);
}

}  // namespace fcplan::planning_steps
