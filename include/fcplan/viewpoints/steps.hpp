// The steps of skeleton-guided viewpoint generation (paper V), exposed for tests and benchmarks.
// generate_viewpoints (viewpoints.hpp) composes them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "fcplan/core/camera.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/skeleton/decomposition.hpp"
#include "fcplan/viewpoints/surface_units.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"
#include "fcplan/viewpoints/visibility_sets.hpp"

namespace fcplan {

// ---- V-A: volumetric map, internal space, viewpoint sampling rays ---------------------------------

// The occupied and inflated layers at scene.map_resolution_m (inflation: drone radius plus
// viewpoints.safe_margin_m); the internal layer empty, on the same lattice.
VoxelMap build_volumetric_map(const std::vector<Vec3>& points, const ViewpointStageConfig& config);

// Per cloud point, the oriented skeleton point it is allocated to, as an index into the
// decomposition's oriented points flattened subspace by subspace; -1 when not allocated.
struct RayOwners {
  std::vector<int> owner;           // per cloud point
  std::vector<Vec3> origin;         // per flattened oriented point: its position
  std::vector<int> subspace;        // per flattened oriented point
};
RayOwners ray_owners(std::size_t point_count, const Decomposition& decomposition);

// Casts a ray from each oriented point to its allocated points and marks the map voxels before
// the first occupied one as internal (V-A): one ray per surface unit and oriented point, to the
// first of the unit's points allocated to it (`units` on the map's lattice). Rays to the points of
// one 0.4 m voxel from one origin cross the same voxels but near their ends, which the drone's
// inflation covers; the 5-million-point MBS holds ~66 points a voxel. Runs on all cores; the result
// is a set union.
void mark_internal_space(const std::vector<Vec3>& points, const SurfaceUnits& units, const RayOwners& owners,
                         VoxelMap& map);

// Marks as internal every free voxel (neither inflated nor internal) that the free space outside
// the grid cannot reach through face-adjacent free voxels: pockets enclosed by the inflated
// structure, where a viewpoint could never be flown to. With a flight floor
// (SceneConfig::flight_floor_m), the layers below it are taken as blocked: a pocket open only
// below the floor is enclosed too. Returns how many voxels it marked.
std::size_t mark_enclosed_space(VoxelMap& map, double floor_z = -std::numeric_limits<double>::infinity());

// The viewpoint sampling ray through cloud point i: it leaves the surface at the point, pointing
// away from the point's oriented skeleton point. False when the point has no owner.
bool sampling_ray(const std::vector<Vec3>& points, const RayOwners& owners, std::uint32_t i, Vec3& direction);

// With a limit within the flight's reach (build_volumetric_map then gives map.airspace the map's
// lattice, its grown faces closed): marks the voxels the airspace forbids in map.airspace and in
// map.inflated (geometry/airspace_voxels.hpp), then, as internal, the free voxels the start cannot
// reach through free space (pockets the limits close off). Returns the voxels marked internal.
std::size_t mark_airspace_limits(VoxelMap& map, const ViewpointStageConfig& config);

// ---- safety of a viewpoint position ------------------------------------------------------------

class SafetyModel {
 public:
  SafetyModel(const VoxelMap& map, const SurfaceUnits& units, const std::vector<Vec3>& points,
              const ViewpointStageConfig& config);
  // kAirspace: the pose would be safe but for the airspace (in a voxel map.airspace forbids, or,
  // outside the map, within the inflation of a limit).
  enum class Verdict { kSafe, kInternal, kTooClose, kBelowGround, kAirspace };
  Verdict check(const Vec3& p) const;
  bool safe(const Vec3& p) const { return check(p) == Verdict::kSafe; }
  // The nearest a viewpoint may come to the cloud: the clearance, or the inflation when that is more.
  double clearance_m() const { return std::max(clearance_m_, inflation_m_); }

 private:
  const VoxelMap& map_;
  const SurfaceUnits& units_;
  const std::vector<Vec3>& points_;
  bool has_ground_;
  double min_z_;
  double clearance_m_;
  double inflation_m_;
  const VoxelGrid* airspace_;  // null without a limit within the flight's reach
  Airspace limits_;  // a copy: the limits outside the map
  double home_z_;
};

// ---- candidates (eq. 3) ------------------------------------------------------------------------

struct Candidate {
  Pose pose;
  int subspace = 0;
  UnitSet seen;        // units seen from the pose
};

// A pose at distance `distance` from surface point `target` along `direction`, looking back at the
// target (eq. 3), its pitch clamped to the gimbal range. `clamped` tells whether it was.
Pose pose_looking_back(const Vec3& target, const Vec3& direction, double distance, const Camera& camera,
                       bool* clamped = nullptr);

// Seed units: per cell of `spacing` voxels (a power of two up to SurfaceUnits::kCellVoxels) and per
// direction class (the dominant axis and sign of `direction`), the unit nearest the class's centroid.
// `direction[u]` must be non-zero for the units to consider (`include[u]` true), ascending ids out.
std::vector<std::uint32_t> seed_units(const SurfaceUnits& units, const std::vector<Vec3>& points,
                                      const std::vector<Vec3>& direction, const std::vector<char>& include,
                                      int spacing);

// Why a surface unit has no viewpoint that sees it.
// kAirspace: a pose the airspace forbids (SafetyModel's kAirspace) would see it, no allowed one does.
enum class UnseenReason : std::uint8_t { kNone, kOccluded, kGimbal, kInternal, kAirspace };

// ---- V-C: iterative updates of viewpoint pose ---------------------------------------------------

// Gives each unit seen by several viewpoints to the one that sees most (weighted by points; ties to
// the lower index); only units with `open[u]` count. Returns per viewpoint its assigned units.
std::vector<UnitSet> assign_units(const std::vector<Candidate>& viewpoints, const SurfaceUnits& units,
                                  const std::vector<char>& open);

// The gravitation-like model (eq. 4-5): from the richest viewpoint to the poorest, pull each toward
// its active neighbours within r_q that are credited with fewer points, re-aim it at the centroid
// of its own and their units, and set those neighbours dormant. Returns the indices of the
// viewpoints that stay active; `moved[i]` tells whether viewpoint i got a new pose (its `seen` set
// is then stale).
struct GravitationResult {
  std::vector<int> active;
  std::vector<char> moved;
  int merged = 0;  // viewpoints set dormant
};
GravitationResult gravitate(std::vector<Candidate>& viewpoints, const std::vector<UnitSet>& assigned,
                            const SurfaceUnits& units, const std::vector<Vec3>& points, const SafetyModel& safety,
                            const Camera& camera, double radius_m);

// ---- set cover (added step) ---------------------------------------------------------------------

// Lazy greedy weighted set cover: picks candidates by the points they add until every unit that any
// of them sees is covered (or the best adds fewer than `min_gain_points`), then drops any pick
// whose units the others cover. Returns indices into `candidates`, in pick order.
std::vector<int> greedy_set_cover(const std::vector<Candidate>& candidates, const SurfaceUnits& units,
                                  std::uint32_t min_gain_points = 1);

// Points of the units covered by the union of the given candidates' `seen` sets.
std::uint64_t covered_points(const std::vector<Candidate>& candidates, const std::vector<int>& chosen,
                             const SurfaceUnits& units, std::vector<char>* covered = nullptr);

}  // namespace fcplan
