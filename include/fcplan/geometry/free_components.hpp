// The 6-connected components of a grid's free voxels, found on runs of free voxels along x that
// union-find joins where runs of face-adjacent rows (y - 1, z - 1) overlap: the cost of the runs
// (~1e5 on a benchmark scene's map), not of the voxels (a flood over Pipe's 3.6 million took 200
// ms). Free voxels on a face of the grid touch the free outside, so their components are one: the
// outer component. Used for the enclosed free space (viewpoints) and for telling unreachable
// path-search ends at once (planning).
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

struct FreeComponents {
  struct Run {
    int x0, x1;  // [x0, x1) along x
  };
  std::vector<Run> runs;                // row by row (row = y + z * dims.y), each row's by x
  std::vector<std::size_t> row_first;   // per row + 1: the row's first run
  std::vector<std::int32_t> label;      // per run: 0 the outer component, 1, 2, ... the enclosed ones
  std::int32_t labels = 0;              // components, the outer one included (it may be empty)
  std::size_t row_base(std::size_t row, const Index3& dims) const { return row * static_cast<std::size_t>(dims.x()); }
};

// A voxel is free when neither `blocked` nor `also` (on the same lattice; may be null) marks it.
FreeComponents free_components(const VoxelGrid& blocked, const VoxelGrid* also);

}  // namespace fcplan
