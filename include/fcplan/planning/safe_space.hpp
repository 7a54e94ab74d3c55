// Collision-free legs between two positions (paper VI, "the path length searched by A*"): the
// straight segment when every voxel it crosses is free, else an A* search on the map's lattice
// (26-connected, no corner cutting), first on a lattice twice as coarse (kept when every segment of
// its path is free on the map; skipped when the ends lie in different free components of it),
// shortened by pulling the string between visible points.
// A voxel is blocked when the map's inflated or internal grid marks it; the inflated grid keeps a
// drone centred in a free voxel at least the drone radius from every cloud point, and a segment
// through free voxels only keeps it too (up to the traversal's rounding at voxel corners).
// Everything outside the grid is free, except below a floor when one is given (the scene's flight
// floor, SceneConfig::flight_floor_m): a detour then passes through voxel centres at or above it,
// but for the centres of its ends' own voxels, so that a path between two viewpoints above the
// ground cannot pass under it. A detour from an end below the floor (a start lower than the
// ground) may use the layers down to that end's. Queries are const and thread safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/geometry/voxel_grid.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

struct Leg {
  std::vector<Vec3> via;   // pass-through points strictly between the two ends (empty: straight)
  double length_m = 0.0;   // of the polyline from one end through `via` to the other
  bool reachable = true;   // false: A* found no path; `length_m` is then the straight length
  bool searched = false;   // the straight segment was blocked and A* ran
};

class SafeSpace {
 public:
  // Keeps references to the map's grids (the map must outlive this object); no copy of them is
  // made unless the internal grid lies on another lattice.
  // `floor_z`: the lowest height a detour's voxel centres may take (none by default).
  explicit SafeSpace(const VoxelMap& map, double floor_z = -std::numeric_limits<double>::infinity());
  ~SafeSpace();
  SafeSpace(const SafeSpace&) = delete;
  SafeSpace& operator=(const SafeSpace&) = delete;

  const VoxelGrid& lattice() const { return inflated_; }
  bool blocked(const Index3& i) const { return inflated_.get(i) != 0 || (internal_ && internal_->get(i) != 0); }
  bool blocked(const Vec3& p) const { return blocked(inflated_.index_of(p)); }
  // Whether every voxel the segment a -> b crosses is free.
  bool segment_free(const Vec3& a, const Vec3& b) const;
  // The leg from a to b (straight, or A* and string pulling when the segment is blocked).
  Leg leg(const Vec3& a, const Vec3& b) const;
  // The A* leg with string pulling, whether or not the straight segment is free. The search runs
  // in growing windows around the two ends, then in the whole domain (the grid and the ends), and
  // returns the shortest path of the first box that has one.
  Leg detour(const Vec3& a, const Vec3& b) const;
  // Whether a coarse search has failed or run long and labelled the coarse lattice's free
  // components: from then on, pairs whose ends lie in different ones skip the coarse search (it
  // could only fail).
  bool coarse_components_labelled() const { return have_coarse_components_.load(std::memory_order_acquire); }
  // How many searches ran past kPopsBeforeLabelling cells (and asked the components).
  int long_searches() const { return long_searches_.load(std::memory_order_relaxed); }

 private:
  // The points strictly between a and b of a lattice path from a's voxel to b's voxel, such that
  // every hop of the polyline a, points, b is free when a's and b's voxels are; nullopt when there
  // is no path. The end voxels are entered even if blocked (a start inside the inflation must
  // still be able to leave it).
  std::optional<std::vector<Vec3>> astar(const Vec3& a, const Vec3& b) const;
  // The same on `lattice` (the map's, or the coarse one) with `also` blocked too: up to `windows`
  // boxes (at most 3) growing around the ends, the third the whole domain.
  // `floor`: search_floor's layer, below which only the ends' own cells may be entered.
  std::vector<Index3> lattice_path(const VoxelGrid& lattice, const VoxelGrid* also, const Index3& s, const Index3& g,
                                   int windows, int floor) const;
  // A coarse path (cell centres, ends included) from a to b with its failing hops replaced by
  // short searches on the map's lattice, in the form astar() returns; nullopt when a hop cannot be
  // mended within one window.
  std::optional<std::vector<Vec3>> mend(const Vec3& a, const std::vector<Vec3>& coarse, const Vec3& b) const;
  // Whether every segment of the polyline a, inner centres, b crosses free voxels only.
  bool polyline_free(const Vec3& a, const std::vector<Vec3>& centres, const Vec3& b) const;
  // Free space falls into components (6-connected; everything outside the grid is one of them).
  // They are labelled on the first search that fails or runs long, so that pairs with ends in
  // different components fail at once instead of searching the whole domain.
  void label_components() const;
  // Whether no path can join cells s and g on the map's (coarse) lattice: their components, or
  // those of a blocked end's free face neighbours, differ.
  bool separated(const Index3& s, const Index3& g) const;
  bool coarse_separated(const Index3& s, const Index3& g) const;
  // The same on `lattice` (the map's inflated grid or coarse_), labelling its components first if
  // no search has yet.
  bool separated_on(const VoxelGrid& lattice, const Index3& s, const Index3& g) const;
  // Cells a search visits before it asks whether its ends are separated at all.
  static constexpr long kPopsBeforeLabelling = 32768;
  // Search boxes up to this many cells reuse their thread's memory (MBS's windows: ~0.1-0.5 M).
  static constexpr double kReusedCells = 4.0e6;

  // The lowest layer of `lattice` a search from a to b may pass through: that of the voxel centres
  // at or above floor_z_, or lower, down to an end's own layer, when that end lies below floor_z_.
  int search_floor(const VoxelGrid& lattice, const Vec3& a, const Vec3& b) const;

  const VoxelGrid& inflated_;
  double floor_z_;
  VoxelGrid resampled_;                 // the internal grid on the inflated grid's lattice, if needed
  // Twice as coarse: a cell is blocked when any of its 2 x 2 x 2 map voxels is. A search here visits
  // an eighth of the cells; a path found on it crosses free map voxels only (checked, else the
  // search runs on the map's lattice).
  VoxelGrid coarse_;
  mutable std::once_flag coarse_labelled_;
  mutable std::atomic<bool> have_coarse_components_{false};
  mutable LargeVector<std::int32_t> coarse_component_;  // per coarse cell; -1 blocked; 0 the outer component
  const VoxelGrid* internal_ = nullptr;  // null when the map has no internal voxels
  mutable std::once_flag labelled_;
  mutable std::atomic<bool> have_components_{false};
  mutable LargeVector<std::int32_t> component_;  // per voxel; -1 blocked; 0 the outer component
  mutable std::atomic<int> long_searches_{0};
  // Per thread, the memory its searches reuse (detail::AstarScratch).
  struct SearchMemory;
  std::unique_ptr<SearchMemory> search_memory_;
};

}  // namespace fcplan
