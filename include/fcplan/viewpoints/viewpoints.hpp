// Skeleton-guided viewpoint generation (paper V).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/geometry/voxel_grid.hpp"
#include "fcplan/skeleton/decomposition.hpp"

namespace fcplan {

// The volumetric map at scene.map_resolution_m (V-A).
struct VoxelMap {
  VoxelGrid occupied;  // 1 where the cloud has points
  VoxelGrid inflated;  // 1 where a drone centre would come closer than drone radius (+ margin)
  VoxelGrid internal;  // 1 inside the structure (between the skeleton and the surface), and in
                       // free pockets the outside cannot reach (mark_enclosed_space), or, with an
                       // airspace, the start cannot reach (mark_airspace_limits)
  VoxelGrid airspace;  // with a limit within the flight's reach: 1 where the airspace forbids a
                       // drone centre (mark_airspace_limits), also set in `inflated`; else empty
  // Whether a drone centred at p is safe (not inflated, not internal, above the ground if any).
  bool is_free(const Vec3& p) const { return inflated.at(p) == 0 && internal.at(p) == 0; }
};

struct Viewpoint {
  Pose pose;
  int subspace = 0;
  int seen_voxels = 0;  // surface voxels this viewpoint is credited with
};

// What one step of the generation left: its viewpoints and the points they see (surface units
// weighted by their points; the coverage metric's count up to the unit approximation).
struct ViewpointStep {
  std::string name;
  int viewpoints = 0;
  std::uint64_t covered_points = 0;
  int poses_evaluated = 0;  // visibility sets computed in this step
  int bounds_refreshed = 0; // greedy method: upper bounds brought up to date in this step
  double time_ms = 0.0;
  long long lines_of_sight = 0;  // greedy method: occlusion walks of the evaluations in this step
  int early_stops = 0;           // greedy method: evaluations stopped once they could not win (a
                                 // candidate resumed and stopped again counts twice)
  int capped_picks = 0;          // greedy method: picks taken by viewpoints.max_evaluations_per_pick
};

struct ViewpointResult {
  VoxelMap map;
  std::vector<Viewpoint> viewpoints;
  std::vector<int> count_per_subspace;
  // Surface voxels that stayed unseen, by reason: every safe pose tried was occluded; only poses
  // beyond the gimbal's pitch range would see them; no safe pose near them (inside the structure,
  // too close to it, below the ground); only poses the airspace forbids would see them.
  int unseen_occluded = 0, unseen_gimbal = 0, unseen_internal = 0, unseen_airspace = 0;
  // The cloud points of the units seen only from forbidden space (unseen_airspace), ascending.
  std::vector<std::uint32_t> airspace_only_points;
  std::size_t enclosed_voxels = 0;       // free map voxels the outside cannot reach, marked internal
  int surface_voxels = 0;                // coverage units (occupied map voxels)
  std::uint64_t total_points = 0;        // cloud points in them
  std::uint64_t covered_points = 0;      // points of the units the viewpoints see
  std::vector<ViewpointStep> steps;      // per step, in order (report.json viewpoint_steps)
  std::vector<std::uint64_t> pick_gains; // greedy method: points each pick added, in pick order
  double map_time_ms = 0.0;              // volumetric map and internal space
  double time_ms = 0.0;                  // the rest: viewpoint generation after the map
};

// Throws PlanningError for an empty cloud, ConfigError for an invalid configuration (or settings
// under which no viewpoint can be kept: ViewpointStageConfig::validate).
ViewpointResult generate_viewpoints(const SurfaceCloud& cloud, const DecompositionResult& decomposition,
                                    const ViewpointStageConfig& config);

}  // namespace fcplan
