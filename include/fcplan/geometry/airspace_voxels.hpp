// The airspace (core/airspace.hpp) on a voxel grid: the voxels a drone's centre may not enter.
#pragma once

#include "fcplan/core/airspace.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

// Sets to 1 every voxel of `grid` any point of which lies within `inflation_m` of a limit: in or
// near a keep-out (a box or prism grown by the inflation on every side), outside the fence shrunk
// by it, above the ceiling (home_z + ceiling_m) less it. Returns how many voxels it set.
std::size_t mark_airspace(VoxelGrid& grid, const Airspace& airspace, double home_z, double inflation_m);

// Sets to 1 the grid's outermost layer of voxels on the faces given ([axis][0]: the low face,
// [axis][1]: the high one), so that the flight cannot leave the map there: outside the grid nothing
// is known of the limits (geometry/voxel_grid.hpp reads it as free). Returns how many it set.
std::size_t close_faces(VoxelGrid& grid, const std::array<std::array<bool, 2>, 3>& faces);

// The box a map must cover so that every allowed position within `reach_m` of `box` is in it:
// `box` grown by the reach, cut to the fence's bounds and below the ceiling (each grown by
// `inflation_m` and a voxel of `resolution_m`, so that the cut runs through blocked voxels), never
// less than `box` itself.
Aabb airspace_map_bounds(const Aabb& box, double reach_m, const Airspace& airspace, double home_z, double inflation_m,
                         double resolution_m);

// Whether any limit forbids a point of `box` (a keep-out meets it, the fence's boundary crosses it
// or leaves it outside, the ceiling lies below its top); conservative for prisms (their polygon's
// bounds). A map need not reach limits that no flight within `box` can come near.
bool airspace_reaches(const Airspace& airspace, const Aabb& box, double home_z);

}  // namespace fcplan
