// A brute-force oracle for free-space connectivity, shared by the map and path-search tests: the
// 6-connected components of the free voxels of a grid, found by a breadth-first flood per component,
// and which of them reach the grid's faces (the free outside).
#pragma once

#include <vector>

#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan::test {

struct FreeComponents {
  std::vector<int> label;     // per voxel (the grid's linear index): its component, -1 when not free
  std::vector<char> outside;  // per component: a voxel of it lies on a face of the grid
};

// `is_free(const Index3&)` tells the free voxels of `grid`'s lattice.
template <class IsFree>
FreeComponents free_components(const VoxelGrid& grid, IsFree&& is_free) {
  FreeComponents out;
  out.label.assign(grid.size(), -1);
  const Index3 d = grid.dims();
  for (std::size_t seed = 0; seed < grid.size(); ++seed) {
    if (out.label[seed] >= 0 || !is_free(grid.unlinear(seed))) continue;
    const int id = static_cast<int>(out.outside.size());
    out.outside.push_back(0);
    std::vector<Index3> queue{grid.unlinear(seed)};
    out.label[seed] = id;
    while (!queue.empty()) {
      const Index3 c = queue.back();
      queue.pop_back();
      if (c.x() == 0 || c.y() == 0 || c.z() == 0 || c.x() + 1 == d.x() || c.y() + 1 == d.y() || c.z() + 1 == d.z())
        out.outside[id] = 1;
      for (int axis = 0; axis < 3; ++axis)
        for (int step = -1; step <= 1; step += 2) {
          Index3 n = c;
          n[axis] += step;
          if (!grid.inside(n) || out.label[grid.linear(n)] >= 0 || !is_free(n)) continue;
          out.label[grid.linear(n)] = id;
          queue.push_back(n);
        }
    }
  }
  return out;
}

}  // namespace fcplan::test
