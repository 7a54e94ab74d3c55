// Safe flight corridors (paper VI, last part, eq. for tp_i(t) in CP(i)): for each straight stretch of
// the coverage path, an axis-aligned box of free space on the inflated voxel map, grown outward from
// the stretch voxel layer by voxel layer. A box free of inflated voxels keeps the drone's centre at
// least the drone radius from the cloud, so a trajectory inside its corridors is safe.
#pragma once

#include <limits>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

struct CorridorOptions {
  double max_growth_m = 3.0;  // how far each face may move beyond the stretch's own voxels
  int max_split_depth = 12;   // halvings of a stretch whose bounding voxels are not all free
  // No box reaches below this height, unless its stretch does (SceneConfig::flight_floor_m).
  double floor_z = -std::numeric_limits<double>::infinity();
};

// A straight stretch a -> b and the corridor assigned to it.
struct CorridorSegment {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  Aabb box;
  // True when the stretch itself crosses inflated voxels: it runs through unsafe space and `box` is
  // only its bounding box (the caller reports it). A part that only grazes an inflated voxel's corner
  // is not blocked; its box is its own bounding box, without growth.
  bool blocked = false;
};

// Whether every voxel of the box of voxel indices [lo, hi] (inclusive) is free (0). Outside the grid
// counts as free, as VoxelGrid::get reads it.
bool voxels_free(const VoxelGrid& grid, const Index3& lo, const Index3& hi);

// The corridor of a -> b: the stretch is halved until the voxels of each part's bounding box are
// all free (a diagonal stretch past a corner needs this) or the part is a voxel long, then each free
// part's box grows face by face, round-robin, while the next voxel layer is free and within
// `max_growth_m`. Parts come in order from a, each part's end being the next part's start;
// consecutive blocked parts are merged into one.
std::vector<CorridorSegment> build_corridors(const Vec3& a, const Vec3& b, const VoxelGrid& inflated,
                                             const CorridorOptions& options);

// Whether p lies in the box, within `tolerance_m`.
bool in_box(const Aabb& box, const Vec3& p, double tolerance_m = 0.0);
// How far p lies outside the box (0 inside).
double box_excursion(const Aabb& box, const Vec3& p);

}  // namespace fcplan
