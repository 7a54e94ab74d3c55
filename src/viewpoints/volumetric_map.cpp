// V-A: the volumetric map, the internal space and the viewpoint sampling rays.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "fcplan/geometry/airspace_voxels.hpp"
#include "fcplan/geometry/free_components.hpp"
#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {

namespace {

// The trajectory's corridors grow up to TrajectoryConfig's corridor_growth_m (3 m by default) beyond
// the path between viewpoints: the flight's reach from the structure and the start is the viewpoint
// distance, the inflation, four voxels and that growth.
constexpr double kCorridorGrowthM = 3.0;

// Which faces of the map grow out to the flight's reach and close there: those with a limit in the
// slab beyond them, within the reach of `base` (the structure and the start). A point within the
// reach that the grown map leaves out lies beyond a face whose slab holds no limit. Limits farther
// out cost nothing; the trajectory check still measures every sample against every limit.
struct MapFaces {
  bool airspace = false;  // some limit lies within the reach: the map marks it
  std::array<std::array<bool, 2>, 3> grow{};
};
MapFaces faces_to_grow(const Aabb& base, const ViewpointStageConfig& config) {
  MapFaces out;
  if (config.airspace.empty()) return out;
  const double home_z = config.scene.start_m->z();
  const double reach = *config.viewpoints.distance_m + config.scene.drone_radius_m + config.viewpoints.safe_margin_m +
                       4.0 * *config.scene.map_resolution_m + kCorridorGrowthM;
  const Aabb r{base.min - Vec3::Constant(reach), base.max + Vec3::Constant(reach)};
  out.airspace = airspace_reaches(config.airspace, r, home_z);
  for (int k = 0; k < 3 && out.airspace; ++k)
    for (int side = 0; side < 2; ++side) {
      Aabb slab = r;
      if (side == 0) slab.max[k] = base.min[k];
      else slab.min[k] = base.max[k];
      out.grow[k][side] = airspace_reaches(config.airspace, slab, home_z);
    }
  return out;
}

}  // namespace

VoxelMap build_volumetric_map(const std::vector<Vec3>& points, const ViewpointStageConfig& config) {
  const double res = *config.scene.map_resolution_m;
  const double inflation = config.scene.drone_radius_m + config.viewpoints.safe_margin_m;
  // Padding: the inflation must fit inside the grid around the outermost points.
  const double padding = std::ceil(inflation / res + 1.0) * res;
  const Aabb cloud_box = bounds_of(points);
  Aabb box = cloud_box;
  MapFaces faces;
  if (!config.airspace.empty()) {
    // With a limit in reach the map holds the start, and its faces with a limit beyond them reach
    // past the viewpoints' distance from the structure (cut at the fence and the ceiling).
    const Vec3 start = *config.scene.start_m;
    const Aabb base{cloud_box.min.cwiseMin(start), cloud_box.max.cwiseMax(start)};
    faces = faces_to_grow(base, config);
    if (faces.airspace) {
      const Aabb grown = airspace_map_bounds(base, *config.viewpoints.distance_m + inflation + 4.0 * res,
                                             config.airspace, start.z(), inflation, res);
      box = base;
      for (int k = 0; k < 3; ++k) {
        if (faces.grow[k][0]) box.min[k] = grown.min[k];
        if (faces.grow[k][1]) box.max[k] = grown.max[k];
      }
      // Grown by whole voxels: the lattice stays the one the cloud alone gets.
      box.min = cloud_box.min - ((cloud_box.min - box.min) / res).array().ceil().matrix() * res;
    }
  }
  VoxelMap map;
  map.occupied = VoxelGrid(box, res, padding);
  map.occupied.mark_points(points, 1);
  map.inflated = map.occupied.inflated(inflation);
  map.internal = VoxelGrid(box, res, padding);
  if (faces.airspace) {
    map.airspace = VoxelGrid(box, res, padding);  // the limits: mark_airspace_limits
    close_faces(map.airspace, faces.grow);
  }
  return map;
}

RayOwners ray_owners(std::size_t point_count, const Decomposition& d) {
  RayOwners r;
  r.owner.assign(point_count, -1);
  for (int s = 0; s < static_cast<int>(d.oriented.size()); ++s)
    for (std::size_t i = 0; i < d.oriented[s].size(); ++i) {
      const int flat = static_cast<int>(r.origin.size());
      r.origin.push_back(d.oriented[s][i].position);
      r.subspace.push_back(s);
      if (s < static_cast<int>(d.allocated.size()) && i < d.allocated[s].size())
        for (int p : d.allocated[s][i])
          if (p >= 0 && static_cast<std::size_t>(p) < point_count) r.owner[p] = flat;
    }
  return r;
}

namespace {

// traverse_segment's walk from a to b (the same crossings, accumulated the same way, the same
// guard against rounding), specialised to marking: the voxels before the first occupied one are
// set in `internal`. Each step moves one linear index by one stride, where the generic walk with
// its visitor recomputed the index and bounds of every voxel (the 5-million-point MBS casts 5 M
// of these rays).
void mark_until_occupied(const VoxelGrid& occupied, std::uint8_t* internal, const Vec3& a, const Vec3& b) {
  const double res = occupied.resolution();
  const Vec3 ga = (a - occupied.origin()) / res, gb = (b - occupied.origin()) / res;
  const Index3& dims = occupied.dims();
  const long stride[3] = {1, dims.x(), static_cast<long>(dims.x()) * dims.y()};
  int cur[3], last[3], step[3];
  double t_max[3], t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    cur[k] = static_cast<int>(std::floor(ga[k]));
    last[k] = static_cast<int>(std::floor(gb[k]));
    const double d = gb[k] - ga[k];
    if (d > 0) {
      step[k] = 1;
      t_delta[k] = 1.0 / d;
      t_max[k] = (std::floor(ga[k]) + 1.0 - ga[k]) * t_delta[k];
    } else if (d < 0) {
      step[k] = -1;
      t_delta[k] = -1.0 / d;
      t_max[k] = (ga[k] - std::floor(ga[k])) * t_delta[k];
    } else {
      step[k] = 0;
      t_delta[k] = kInf;
      t_max[k] = kInf;
    }
  }
  const int n = std::abs(last[0] - cur[0]) + std::abs(last[1] - cur[1]) + std::abs(last[2] - cur[2]);
  const std::uint8_t* occ = occupied.data().data();
  const auto inside = [&] {
    return cur[0] >= 0 && cur[1] >= 0 && cur[2] >= 0 && cur[0] < dims.x() && cur[1] < dims.y() && cur[2] < dims.z();
  };
  long index = cur[0] + cur[1] * stride[1] + cur[2] * stride[2];
  // Concurrent rays mark the same voxels; every write stores 1, so relaxed atomic stores give the
  // same set whatever the thread count.
  const auto visit = [&] {
    if (!inside()) return true;
    if (occ[index] != 0) return false;  // the surface: the sampling ray starts here
    std::atomic_ref<std::uint8_t>(internal[index]).store(1, std::memory_order_relaxed);
    return true;
  };
  if (!visit()) return;
  for (int i = 0; i < n; ++i) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    if (cur[k] == last[k]) {  // never past the last voxel along an axis already reached
      int alt = -1;
      for (int j = 0; j < 3; ++j)
        if (cur[j] != last[j] && (alt < 0 || t_max[j] < t_max[alt])) alt = j;
      if (alt < 0) break;
      k = alt;
    }
    cur[k] += step[k];
    index += step[k] * stride[k];
    t_max[k] += t_delta[k];
    if (!visit()) return;
  }
}

}  // namespace

void mark_internal_space(const std::vector<Vec3>& points, const SurfaceUnits& units, const RayOwners& owners,
                         VoxelMap& map) {
  const VoxelGrid& occupied = map.occupied;
  std::uint8_t* internal = map.internal.data().data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, units.size(), 64), [&](const auto& r) {
    std::vector<int> cast;  // the owners of this unit's points already cast to
    for (std::size_t u = r.begin(); u != r.end(); ++u) {
      cast.clear();
      for (auto p = units.points_begin(u); p != units.points_end(u); ++p) {
        const int o = owners.owner[*p];
        if (o < 0 || std::find(cast.begin(), cast.end(), o) != cast.end()) continue;
        cast.push_back(o);
        mark_until_occupied(occupied, internal, owners.origin[o], points[*p]);
      }
    }
  });
}

// Free space that no free path connects to the grid's faces (geometry/free_components.hpp).
std::size_t mark_enclosed_space(VoxelMap& map, double floor_z) {
  LargeVector<std::uint8_t>& internal = map.internal.data();
  if (internal.size() != map.inflated.size()) return 0;  // no map (an empty cloud)
  // The flight keeps above the floor, so the layers below it join no pockets: a bell standing on
  // the ground, open only at its rim, encloses what it covers.
  const int floor = std::isfinite(floor_z) ? std::min(map.inflated.first_layer_at_or_above(floor_z), map.inflated.dims().z()) : 0;
  VoxelGrid below;
  if (floor > 0) {
    below = map.internal;
    const std::size_t layer = static_cast<std::size_t>(map.inflated.dims().x()) * map.inflated.dims().y();
    std::fill(below.data().begin(), below.data().begin() + static_cast<std::ptrdiff_t>(layer * floor), std::uint8_t{1});
  }
  const FreeComponents free = free_components(map.inflated, floor > 0 ? &below : &map.internal);
  const Index3 d = map.inflated.dims();
  std::size_t marked = 0;
  for (std::size_t row = 0; row + 1 < free.row_first.size(); ++row)
    for (std::size_t i = free.row_first[row]; i < free.row_first[row + 1]; ++i) {
      if (free.label[i] == 0) continue;
      const std::size_t base = free.row_base(row, d);
      const auto [x0, x1] = free.runs[i];
      std::fill(internal.begin() + static_cast<std::ptrdiff_t>(base + x0),
                internal.begin() + static_cast<std::ptrdiff_t>(base + x1), std::uint8_t{1});
      marked += static_cast<std::size_t>(x1 - x0);
    }
  return marked;
}

bool sampling_ray(const std::vector<Vec3>& points, const RayOwners& owners, std::uint32_t i, Vec3& direction) {
  const int o = owners.owner[i];
  if (o < 0) return false;
  const Vec3 d = points[i] - owners.origin[o];
  const double len = d.norm();
  if (!(len > 1e-9)) return false;
  direction = d / len;
  return true;
}

std::size_t mark_airspace_limits(VoxelMap& map, const ViewpointStageConfig& config) {
  if (map.airspace.size() == 0 || map.inflated.size() == 0) return 0;  // no limit within reach
  const Vec3 start = *config.scene.start_m;
  mark_airspace(map.airspace, config.airspace, start.z(), config.scene.drone_radius_m + config.viewpoints.safe_margin_m);
  auto& inflated = map.inflated.data();
  const auto& forbidden = map.airspace.data();
  for (std::size_t k = 0; k < inflated.size(); ++k) inflated[k] |= forbidden[k];
  // The components of the free space; the start's (or those of its free neighbours, when its own
  // voxel is blocked) are the reachable ones.
  const FreeComponents free = free_components(map.inflated, &map.internal);
  const Index3 d = map.inflated.dims();
  const auto label_at = [&](const Index3& v) -> std::int32_t {
    if (!map.inflated.inside(v)) return -1;
    const std::size_t row = static_cast<std::size_t>(v.y()) + static_cast<std::size_t>(v.z()) * d.y();
    for (std::size_t i = free.row_first[row]; i < free.row_first[row + 1]; ++i)
      if (free.runs[i].x0 <= v.x() && v.x() < free.runs[i].x1) return free.label[i];
    return -1;
  };
  const Index3 s = map.inflated.index_of(start);
  std::vector<std::int32_t> reachable;
  if (const std::int32_t l = label_at(s); l >= 0) reachable.push_back(l);
  for (int dz = -1; dz <= 1 && reachable.empty(); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (const std::int32_t l = label_at(s + Index3(dx, dy, dz)); l >= 0) reachable.push_back(l);
  if (reachable.empty()) return 0;  // a start boxed in: the path search reports what it cannot reach
  LargeVector<std::uint8_t>& internal = map.internal.data();
  std::size_t marked = 0;
  for (std::size_t row = 0; row + 1 < free.row_first.size(); ++row)
    for (std::size_t i = free.row_first[row]; i < free.row_first[row + 1]; ++i) {
      if (std::find(reachable.begin(), reachable.end(), free.label[i]) != reachable.end()) continue;
      const std::size_t base = free.row_base(row, d);
      std::fill(internal.begin() + static_cast<std::ptrdiff_t>(base + free.runs[i].x0),
                internal.begin() + static_cast<std::ptrdiff_t>(base + free.runs[i].x1), std::uint8_t{1});
      marked += static_cast<std::size_t>(free.runs[i].x1 - free.runs[i].x0);
    }
  return marked;
}

SafetyModel::SafetyModel(const VoxelMap& map, const SurfaceUnits& units, const std::vector<Vec3>& points,
                         const ViewpointStageConfig& config)
    : map_(map),
      units_(units),
      points_(points),
      has_ground_(config.scene.ground()),
      // At or above the flight floor by half a voxel, so that a viewpoint's voxel centre is at or
      // above it (this binds only when the safe height is below the drone radius + half a voxel).
      min_z_(std::max(config.scene.ground_z_m.value_or(0.0) + config.scene.ground_safe_height_m,
                      config.scene.flight_floor_m() + 0.5 * *config.scene.map_resolution_m)),
      clearance_m_(*config.viewpoints.min_clearance_m),
      inflation_m_(config.scene.drone_radius_m + config.viewpoints.safe_margin_m),
      airspace_(map.airspace.size() > 0 ? &map.airspace : nullptr),
      limits_(config.airspace),
      home_z_(config.scene.start_m.value_or(Vec3::Zero()).z()) {}

SafetyModel::Verdict SafetyModel::check(const Vec3& p) const {
  if (has_ground_ && p.z() < min_z_) return Verdict::kBelowGround;
  if (map_.internal.at(p) != 0) return Verdict::kInternal;
  if (airspace_) {
    // The airspace's voxels are in `inflated` too: a forbidden pose is kAirspace unless the cloud
    // alone would refuse it. Outside the map (beyond a face with no limit near it, or past a closed
    // one) the limits are measured exactly.
    const Index3 v = airspace_->index_of(p);
    if (airspace_->inside(v) ? airspace_->get(v) != 0 : airspace_margin_m(limits_, p, home_z_) < inflation_m_)
      return units_.any_point_within(points_, p, std::max(clearance_m_, inflation_m_)) ? Verdict::kTooClose
                                                                                       : Verdict::kAirspace;
  }
  if (map_.inflated.at(p) != 0) return Verdict::kTooClose;
  if (clearance_m_ > 0.0 && units_.any_point_within(points_, p, clearance_m_)) return Verdict::kTooClose;
  return Verdict::kSafe;
}

}  // namespace fcplan
