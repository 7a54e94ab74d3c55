// Why each evaluation point that no viewpoint sees is unseen (issue 23): exactly one reason per
// point, from the poses that could have seen it.
//
// For an unseen point p, the candidate poses look straight at p from a set of directions (a
// Fibonacci sphere of kDirections) at a set of distances up to the camera's range. A candidate
// "sees" p by the coverage metric's test (eval::CoverageModel: frustum, range, occlusion on the
// evaluation grid); it is admissible by the viewpoint stage's safety model (SafetyModel: inside the
// map's internal or enclosed space, too close to the cloud for viewpoints.min_clearance_m or the
// drone radius, below the ground, in forbidden airspace) and the gimbal's pitch range. The reason
// is the first that holds:
//   not_chosen           an admissible candidate sees it: the cover stopped (at its target, say);
//   gimbal               a candidate sees it that is safe but outside the pitch range;
//   clearance            only candidates too close to the cloud see it;
//   airspace             only candidates in forbidden airspace see it;
//   enclosed             only candidates in internal or enclosed space, or below the ground, see
//                        it (it faces the structure's inside, or the ground);
//   occluded_everywhere  no candidate within range sees it.
// A candidate's line of sight is walked only when it could raise the point's reason, so a point
// that faces an enclosed interior costs one walk, not one per candidate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

enum class UnseenCause : std::uint8_t { kNotChosen, kGimbal, kClearance, kAirspace, kEnclosed, kOccludedEverywhere };
inline constexpr int kUnseenCauses = 6;
const char* unseen_cause_name(UnseenCause r);  // "not_chosen", "gimbal", ... (report.json keys)

// The most unseen points classified one by one; past it, an even sample (UnseenReasons::sampled_every).
inline constexpr std::size_t kMaxUnseenClassified = 20000;

struct UnseenReasons {
  static constexpr std::uint8_t kSeen = 255;
  // Per evaluation point: an UnseenCause, or kSeen (and for the unseen points left out of a
  // sample, kSeen too: count holds the scaled figures).
  std::vector<std::uint8_t> reason;
  std::size_t sampled_every = 1;  // 1: every unseen point classified
  std::size_t count[kUnseenCauses] = {};
  std::size_t points = 0, seen = 0;
  double time_ms = 0.0;

  std::size_t unseen() const { return points - seen; }
  std::size_t of(UnseenCause r) const { return count[static_cast<int>(r)]; }
  // Percent of the points a flight could see (not enclosed, occluded everywhere or behind the
  // airspace) that the viewpoints see; 100 when there are none.
  double coverable_coverage() const;
};

// `eval_points` and `viewpoints` in the local frame; `cloud` the planned cloud and `map` the
// viewpoint stage's (ViewpointResult::map) that the admissibility is judged on; `config` the run's
// resolved local config (eval.voxel_m set).
// The causes of the evaluation points `unseen` (indices into `eval_points`, all of which occlude),
// for a caller that knows which are unseen.
std::vector<UnseenCause> unseen_causes(const std::vector<Vec3>& eval_points, const std::vector<std::uint32_t>& unseen,
                                       const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config);

UnseenReasons classify_unseen(const std::vector<Vec3>& eval_points, const std::vector<Pose>& viewpoints,
                              const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config);

}  // namespace fcplan
