#include "fcplan/pipeline/unseen_reasons.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

#include "fcplan/core/airspace.hpp"
#include "fcplan/core/angles.hpp"
#include "fcplan/core/camera.hpp"
#include "fcplan/eval/coverage_model.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {
namespace {

// 64 directions and 6 distances: 384 candidates a point. A direction step of ~25 degrees finds a
// gap in the occluders a few voxels wide at the viewpoint distance; finer sets changed no reason on
// the demo scenes (docs/benchmark.md, issue 23).
constexpr int kDirections = 64;
constexpr std::array<double, 6> kRangeShares = {0.08, 0.2, 0.35, 0.5, 0.7, 0.9};

std::array<Vec3, kDirections> fibonacci_sphere() {
  std::array<Vec3, kDirections> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kDirections;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out[i] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

// The reason a candidate would give the point if it sees it; lower is a better account.
UnseenCause reason_of(SafetyModel::Verdict v, bool pitch_ok) {
  switch (v) {
    case SafetyModel::Verdict::kSafe: return pitch_ok ? UnseenCause::kNotChosen : UnseenCause::kGimbal;
    case SafetyModel::Verdict::kTooClose: return UnseenCause::kClearance;
    case SafetyModel::Verdict::kAirspace: return UnseenCause::kAirspace;
    case SafetyModel::Verdict::kInternal: return UnseenCause::kEnclosed;
    case SafetyModel::Verdict::kBelowGround: return UnseenCause::kEnclosed;  // it faces the ground
  }
  return UnseenCause::kOccludedEverywhere;
}

// A pose too close to the cloud: whether the nearest free space it can reach without crossing the
// surface (a breadth-first walk over the inflated voxels around it, at most `reach_voxels` away) is
// enclosed (the map's internal layer), or there is none (a pose inside a hollow wall, between the
// two sampled faces of a solid). Near a wall inside a closed box, the free space at hand is the
// box's: a smaller clearance would not let a drone in.
bool faces_enclosed(const VoxelMap& map, const Vec3& from, int reach_voxels) {
  const VoxelGrid& g = map.inflated;
  const Index3 start = g.index_of(from);
  if (!g.inside(start)) return false;  // outside the map: the open air
  std::vector<Index3> frontier{start}, next;
  std::vector<std::size_t> visited{g.linear(start)};
  for (int ring = 0; ring <= reach_voxels && !frontier.empty(); ++ring) {
    next.clear();
    for (const Index3& v : frontier) {
      if (g.get(v) == 0) return map.internal.get(v) != 0;  // the nearest free voxel
      for (int k = 0; k < 3; ++k)
        for (const int step : {-1, 1}) {
          const Index3 w = v + step * Index3::Unit(k);
          if (!g.inside(w) || map.occupied.get(w) != 0) continue;
          const std::size_t key = g.linear(w);
          if (std::find(visited.begin(), visited.end(), key) != visited.end()) continue;
          visited.push_back(key);
          next.push_back(w);
        }
    }
    std::swap(frontier, next);
  }
  return true;
}

}  // namespace

const char* unseen_cause_name(UnseenCause r) {
  switch (r) {
    case UnseenCause::kNotChosen: return "not_chosen";
    case UnseenCause::kGimbal: return "gimbal";
    case UnseenCause::kClearance: return "clearance";
    case UnseenCause::kAirspace: return "airspace";
    case UnseenCause::kEnclosed: return "enclosed";
    case UnseenCause::kOccludedEverywhere: return "occluded_everywhere";
  }
  return "?";
}

double UnseenReasons::coverable_coverage() const {
  const std::size_t out = of(UnseenCause::kEnclosed) + of(UnseenCause::kOccludedEverywhere) + of(UnseenCause::kAirspace);
  const std::size_t coverable = points - out;
  return coverable == 0 ? 100.0 : 100.0 * static_cast<double>(seen) / static_cast<double>(coverable);
}

std::vector<UnseenCause> unseen_causes(const std::vector<Vec3>& eval_points, const std::vector<std::uint32_t>& unseen,
                                       const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config) {
  std::vector<UnseenCause> causes(unseen.size(), UnseenCause::kOccludedEverywhere);
  if (unseen.empty()) return causes;
  const EvalStageConfig eval(config);
  const eval::CoverageModel model(eval_points, eval.camera, *eval.eval.voxel_m);
  const ViewpointStageConfig vpc(config);
  const SurfaceUnits units(cloud, map.occupied);
  const SafetyModel safety(map, units, cloud, vpc);
  const std::array<Vec3, kDirections> dirs = fibonacci_sphere();
  const double range = model.camera().max_range();
  const double inflation = config.scene.drone_radius_m + config.viewpoints.safe_margin_m;
  const int reach_voxels = static_cast<int>(std::ceil(
      std::max(config.viewpoints.min_clearance_m.value_or(0.0), inflation) / *config.scene.map_resolution_m)) + 2;
  const double home_z = config.scene.start_m.value_or(Vec3::Zero()).z();
  const double pitch_lo = deg2rad(config.camera.pitch_min()), pitch_hi = deg2rad(config.camera.pitch_max());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, unseen.size(), 16), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const Vec3& p = eval_points[unseen[k]];
      auto best = UnseenCause::kOccludedEverywhere;
      bool any = false;  // some candidate sees it (below the ground counts as none)
      for (const Vec3& u : dirs) {
        for (const double share : kRangeShares) {
          Pose pose;
          pose.position = p + share * range * u;
          look_at(pose.position, p, pose.pitch_rad, pose.yaw_rad);
          const bool pitch_ok = pose.pitch_rad >= pitch_lo - 1e-9 && pose.pitch_rad <= pitch_hi + 1e-9;
          SafetyModel::Verdict verdict = safety.check(pose.position);
          // Too close and forbidden as well: moving away from the cloud alone would not do.
          if (verdict == SafetyModel::Verdict::kTooClose && !config.airspace.empty() &&
              airspace_margin_m(config.airspace, pose.position, home_z) < inflation)
            verdict = SafetyModel::Verdict::kAirspace;
          UnseenCause would = reason_of(verdict, pitch_ok);
          if (would == UnseenCause::kOccludedEverywhere || (any && would >= best)) continue;
          if (!model.sees_point(CameraFrame::of(pose.pitch_rad, pose.yaw_rad), pose.position, unseen[k])) continue;
          if (would == UnseenCause::kClearance && faces_enclosed(map, pose.position, reach_voxels)) {
            would = UnseenCause::kEnclosed;
            if (any && would >= best) continue;
          }
          best = would;
          any = true;
          if (best == UnseenCause::kNotChosen) break;
        }
        if (best == UnseenCause::kNotChosen) break;
      }
      causes[k] = best;
    }
  });
  return causes;
}

UnseenReasons classify_unseen(const std::vector<Vec3>& eval_points, const std::vector<Pose>& viewpoints,
                              const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  UnseenReasons out;
  out.points = eval_points.size();
  out.reason.assign(eval_points.size(), UnseenReasons::kSeen);
  if (eval_points.empty()) return out;
  const EvalStageConfig eval(config);
  const std::vector<char> seen = eval::seen_mask(eval_points, viewpoints, eval);
  std::vector<std::uint32_t> unseen;
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i]) unseen.push_back(static_cast<std::uint32_t>(i));
  out.seen = eval_points.size() - unseen.size();
  // Past kMaxUnseenClassified, an even sample of the unseen points is classified and the counts
  // scaled to all of them: the shares of 20,000 are within a point of the whole's.
  std::vector<std::uint32_t> all_unseen;
  if (unseen.size() > kMaxUnseenClassified) {
    out.sampled_every = (unseen.size() + kMaxUnseenClassified - 1) / kMaxUnseenClassified;
    all_unseen = std::move(unseen);
    for (std::size_t k = 0; k < all_unseen.size(); k += out.sampled_every) unseen.push_back(all_unseen[k]);
  }
  if (!unseen.empty()) {
    const std::vector<UnseenCause> causes = unseen_causes(eval_points, unseen, cloud, map, config);
    for (std::size_t k = 0; k < unseen.size(); ++k) out.reason[unseen[k]] = static_cast<std::uint8_t>(causes[k]);
    for (std::uint32_t i : unseen) ++out.count[out.reason[i]];
  }
  if (!all_unseen.empty()) {
    // Scaled by largest remainders, so that the counts still add up to the unseen points.
    const double scale = static_cast<double>(all_unseen.size()) / static_cast<double>(unseen.size());
    std::size_t total = 0;
    std::array<double, kUnseenCauses> rest{};
    for (int r = 0; r < kUnseenCauses; ++r) {
      const double x = scale * static_cast<double>(out.count[r]);
      out.count[r] = static_cast<std::size_t>(std::floor(x));
      rest[r] = x - std::floor(x);
      total += out.count[r];
    }
    while (total < all_unseen.size()) {
      const int r = static_cast<int>(std::max_element(rest.begin(), rest.end()) - rest.begin());
      ++out.count[r];
      rest[r] = -1.0;
      ++total;
    }
  }
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace fcplan
