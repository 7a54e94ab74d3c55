// Occlusion: whether the straight segment from a camera to a surface point is free.
// BENCHMARK.md: occupied voxels are those of a grid (0.2 m for evaluation, aligned to the world
// origin: boundaries at multiples of the resolution) that contain cloud points;
// the voxels within one voxel of the target point's own voxel (its 26-neighbourhood) do not occlude,
// so a point is not hidden by the surface it lies on.
// This is the reference walk over a byte grid (VoxelGrid, from occupancy_grid). The coverage metric
// and the viewpoint stage walk the same voxels over bit bricks with free-box jumps
// (geometry/sight_walk.hpp, SparseOccupancy), tested against this one.
#pragma once

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

// The box of the occupancy of `points`: min corner at a multiple of `resolution_m` two voxels below
// the points' bounds, max corner two voxels above, so that the block around any point is inside.
Aabb occupancy_box(const std::vector<Vec3>& points, double resolution_m);

// An occupancy grid of a cloud at `resolution_m` (1 = a voxel holding at least one point).
VoxelGrid occupancy_grid(const std::vector<Vec3>& points, double resolution_m);

// Whether the segment eye -> point crosses no occupied voxel of `occupancy` (a VoxelGrid, or any
// grid with origin(), resolution(), index_of() and get()), ignoring the 3x3x3 block of voxels
// around the point's own voxel.
// The traversal runs from the point towards the eye: a hidden point is usually hidden by the
// structure it belongs to, a few voxels away, so the walk stops early; from the eye it would first
// cross metres of free space. The voxels tested are the same either way (up to a segment passing
// exactly through a voxel edge or corner, where the traversal's tie rule picks one neighbour).
template <class Occupancy>
bool line_of_sight(const Occupancy& occupancy, const Vec3& eye, const Vec3& point) {
  const Index3 target = occupancy.index_of(point);
  bool blocked = false;
  bool in_block = true;
  traverse_segment(occupancy, point, eye, [&](const Index3& v) {
    // The block is convex and holds the segment's end, so once the walk has left it, it never
    // comes back: only the voxels after that occlude.
    if (in_block && (v - target).cwiseAbs().maxCoeff() <= 1) return true;
    in_block = false;
    if (occupancy.get(v) != 0) {
      blocked = true;
      return false;
    }
    return true;
  });
  return !blocked;
}

// Frustum, range and occlusion together: the coverage metric's "seen".
template <class Occupancy>
bool sees(const Camera& camera, const CameraFrame& frame, const Vec3& eye, const Occupancy& occupancy,
          const Vec3& point) {
  return camera.in_frustum(frame, eye, point) && line_of_sight(occupancy, eye, point);
}

}  // namespace fcplan
