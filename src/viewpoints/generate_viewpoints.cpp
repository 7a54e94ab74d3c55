// Skeleton-guided viewpoint generation (paper V), the shared steps:
//   V-A  volumetric map, internal space, sampling rays (volumetric_map.cpp);
//   eq. 3 poses along the sampling rays (candidates.cpp);
//   V-B  visibility by ray casting on the metric's occlusion grid (visibility_sets.cpp);
//   then the choice of viewpoints, by the paper's V-C (paper_flow.cpp) or by a lazy greedy set
//   cover (greedy_flow.cpp, the default: see docs/benchmark.md, "What each step contributes").
#include <tbb/parallel_for.h>

#include <algorithm>

#include "fcplan/core/error.hpp"
#include "fcplan/viewpoints/uncovered.hpp"
#include "generator.hpp"

namespace fcplan {
namespace detail {

Generator::Generator(const std::vector<Vec3>& points, const Decomposition& decomposition, const ViewpointStageConfig& config,
                     VoxelMap& map, const RayOwners& owners, SurfaceUnits units)
    : points_(points),
      config_(config),
      owners_(owners),
      units_(std::move(units)),
      occlusion_(SparseOccupancy::of_points(points, *config.eval.voxel_m)),
      camera_(config.camera),
      visibility_(points, units_, occlusion_, camera_, *config.viewpoints.min_clearance_m),
      safety_(map, units_, points, config),
      subspace_count_(decomposition.subspace_count) {
  ray_direction_.assign(units_.size(), Vec3::Zero());
  for (std::size_t u = 0; u < units_.size(); ++u) sampling_ray(points, owners, units_.rep(u), ray_direction_[u]);
  reason_.assign(units_.size(), UnseenReason::kNone);
}

// seed_spacing_m in map voxels, rounded down to a power of two (at most a cell).
int Generator::seed_spacing() const {
  int v = 1;
  while (v < SurfaceUnits::kCellVoxels &&
         2.0 * v * *config_.scene.map_resolution_m <= config_.viewpoints.advanced.seed_spacing_m + 1e-9)
    v *= 2;
  return v;
}

std::vector<Vec3> Generator::seeding_directions(const std::vector<char>& include) const {
  std::vector<Vec3> direction = ray_direction_;
  Vec3 centre = Vec3::Zero();
  for (std::size_t u = 0; u < units_.size(); ++u) centre += points_[units_.rep(u)];
  centre /= static_cast<double>(std::max<std::size_t>(1, units_.size()));
  for (std::size_t u = 0; u < units_.size(); ++u)
    if (include[u] && direction[u].isZero()) {
      direction[u] = (points_[units_.rep(u)] - centre).normalized();
      if (!direction[u].allFinite() || direction[u].isZero()) direction[u] = Vec3::UnitZ();
    }
  return direction;
}

void Generator::sample_uncovered(const std::vector<char>& uncovered, int spacing, std::vector<Pose>& poses,
                                 std::vector<int>& subspaces, std::vector<char>& closer) {
  const std::vector<std::uint32_t> seeds =
      seed_units(units_, points_, seeding_directions(uncovered), uncovered, spacing);
  std::vector<UnitAttempt> attempts(seeds.size());
  tbb::parallel_for(std::size_t{0}, seeds.size(), [&](std::size_t k) {
    attempts[k] = sample_for_unit(units_, points_, seeds[k], ray_direction_[seeds[k]], visibility_, safety_,
                                  *config_.viewpoints.distance_m, config_.viewpoints.advanced.closer_looks);
  });
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    reason_[seeds[k]] = attempts[k].found ? UnseenReason::kNone : attempts[k].reason;
    if (!attempts[k].found) continue;
    poses.push_back(attempts[k].pose);
    subspaces.push_back(subspace_of(seeds[k]));
    closer.push_back(attempts[k].closer ? 1 : 0);
  }
  if (outward_.empty() && std::find(closer.begin(), closer.end(), 1) != closer.end()) {
    outward_.resize(units_.size());
    tbb::parallel_for(std::size_t{0}, units_.size(), [&](std::size_t u) {
      outward_[u] = outward_normal(units_, static_cast<std::uint32_t>(u), ray_direction_[u]);
    });
  }
}

void Generator::finish(const std::vector<Candidate>& chosen, const std::vector<UnitSet>& credited,
                       ViewpointResult& out) {
  out.surface_voxels = static_cast<int>(units_.size());
  out.total_points = units_.point_count();
  out.count_per_subspace.assign(std::max(1, subspace_count_), 0);
  std::vector<char> seen(units_.size(), 0);
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    Viewpoint v;
    v.pose = chosen[k].pose;
    v.subspace = std::clamp(chosen[k].subspace, 0, static_cast<int>(out.count_per_subspace.size()) - 1);
    v.seen_voxels = static_cast<int>(credited[k].size());
    ++out.count_per_subspace[v.subspace];
    out.viewpoints.push_back(v);
    for (std::uint32_t u : chosen[k].seen)
      if (!seen[u]) {
        seen[u] = 1;
        out.covered_points += units_.weight(u);
      }
  }
  // Why the rest stays unseen: from the last attempt at it, or a fresh attempt.
  std::vector<std::uint32_t> unseen;
  for (std::size_t u = 0; u < units_.size(); ++u)
    if (!seen[u]) unseen.push_back(static_cast<std::uint32_t>(u));
  std::vector<UnseenReason> why(unseen.size());
  tbb::parallel_for(std::size_t{0}, unseen.size(), [&](std::size_t k) {
    why[k] = reason_[unseen[k]];
    if (why[k] == UnseenReason::kNone) {
      const UnitAttempt a = sample_for_unit(units_, points_, unseen[k], ray_direction_[unseen[k]], visibility_,
                                            safety_, *config_.viewpoints.distance_m,
                                            config_.viewpoints.advanced.closer_looks);
      // A pose was found but not chosen (its gain fell under min_gain_points): counted as occluded.
      why[k] = a.found ? UnseenReason::kOccluded : a.reason;
    }
  });
  for (std::size_t k = 0; k < unseen.size(); ++k) {
    const UnseenReason r = why[k];
    if (r == UnseenReason::kGimbal) ++out.unseen_gimbal;
    else if (r == UnseenReason::kInternal) ++out.unseen_internal;
    else if (r == UnseenReason::kAirspace) ++out.unseen_airspace;
    else ++out.unseen_occluded;
    if (r == UnseenReason::kAirspace)
      out.airspace_only_points.insert(out.airspace_only_points.end(), units_.points_begin(unseen[k]),
                                      units_.points_end(unseen[k]));
  }
  std::sort(out.airspace_only_points.begin(), out.airspace_only_points.end());
}

}  // namespace detail

ViewpointResult generate_viewpoints(const SurfaceCloud& cloud, const DecompositionResult& decomposition,
                                    const ViewpointStageConfig& config) {
  config.validate();
  if (cloud.points.empty())
    throw PlanningError("generate_viewpoints: the surface cloud has no points; give it the structure's cloud");
  const auto start = detail::Clock::now();
  ViewpointResult out;
  out.map = build_volumetric_map(cloud.points, config);
  const RayOwners owners = ray_owners(cloud.points.size(), decomposition.decomposition);
  SurfaceUnits units(cloud.points, out.map.occupied);
  mark_internal_space(cloud.points, units, owners, out.map);
  out.enclosed_voxels = mark_enclosed_space(out.map, config.scene.flight_floor_m());
  out.enclosed_voxels += mark_airspace_limits(out.map, config);
  out.map_time_ms = detail::ms_since(start);
  detail::Generator generator(cloud.points, decomposition.decomposition, config, out.map, owners, std::move(units));
  if (config.viewpoints.method == ViewpointMethod::kPaper) generator.run_paper(out);
  else generator.run_greedy(out);
  out.time_ms = detail::ms_since(start) - out.map_time_ms;
  return out;
}

}  // namespace fcplan
