#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/visibility.hpp"

#include <string>

#include "fcplan/core/error.hpp"

namespace fcplan {

void SparseOccupancy::init_lattice(const Vec3& origin, double resolution, const Index3& dims) {
  if (!(resolution > 0.0)) throw PlanningError("occupancy resolution must be > 0, got " + std::to_string(resolution));
  origin_ = origin;
  resolution_ = resolution;
  dims_ = dims;
  for (int k = 0; k < 3; ++k) blocks_[k] = (dims_[k] + 7) / 8;
  table_.assign(static_cast<std::size_t>(blocks_.x()) * blocks_.y() * blocks_.z(), kEmpty);
  bricks_.clear();
}

void SparseOccupancy::set(const Index3& i) {
  if (!inside(i)) return;
  std::uint32_t& b = table_[block_linear(i.x() >> 3, i.y() >> 3, i.z() >> 3)];
  if (b == kEmpty) {
    b = static_cast<std::uint32_t>(bricks_.size());
    bricks_.push_back(Brick{});
  }
  const int bit = ((i.z() & 7) << 6) | ((i.y() & 7) << 3) | (i.x() & 7);
  bricks_[b][bit >> 6] |= std::uint64_t{1} << (bit & 63);
}

void SparseOccupancy::view_outside(BlockView& out) const {
  // Outside the block table no block holds points; the distance there is at least the distance
  // to the table and at least that of the nearest block on the table (clamping only brings b closer).
  int outside = 0;
  Index3 inner;
  for (int k = 0; k < 3; ++k) {
    inner[k] = std::clamp(out.block[k], 0, blocks_[k] - 1);
    outside = std::max(outside, std::abs(out.block[k] - inner[k]));
  }
  const std::uint32_t e = table_[block_linear(inner.x(), inner.y(), inner.z())];
  const int inner_distance = e < kFree ? 0 : static_cast<int>(e - kFree) + 1;
  free_box(out, std::max(outside, inner_distance) - 1);
}

// The Chebyshev (L-infinity) distance transform of the non-empty blocks, capped at
// kMaxFreeRadius: separable, one 1D min-max pass per axis, each O(blocks * cap).
void SparseOccupancy::compute_distances() {
  const int cap = kMaxFreeRadius;
  std::vector<std::uint8_t> distance(table_.size(), static_cast<std::uint8_t>(cap));
  for (std::size_t k = 0; k < table_.size(); ++k)
    if (table_[k] != kEmpty) distance[k] = 0;
  std::vector<std::uint8_t> line, out;
  for (int axis = 0; axis < 3; ++axis) {
    const int n = blocks_[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    line.resize(n);
    out.resize(n);
    for (int u = 0; u < blocks_[a1]; ++u)
      for (int v = 0; v < blocks_[a2]; ++v) {
        Index3 b;
        b[a1] = u;
        b[a2] = v;
        auto at = [&](int i) -> std::uint8_t& {
          b[axis] = i;
          return distance[block_linear(b.x(), b.y(), b.z())];
        };
        for (int i = 0; i < n; ++i) line[i] = at(i);
        for (int i = 0; i < n; ++i) {
          int best = line[i];
          for (int d = 1; d < best && d <= cap; ++d) {
            if (i - d >= 0) best = std::min(best, std::max(d, static_cast<int>(line[i - d])));
            if (i + d < n) best = std::min(best, std::max(d, static_cast<int>(line[i + d])));
          }
          out[i] = static_cast<std::uint8_t>(best);
        }
        for (int i = 0; i < n; ++i) at(i) = out[i];
      }
  }
  for (std::size_t k = 0; k < table_.size(); ++k)
    if (table_[k] == kEmpty) table_[k] = kFree + distance[k] - 1u;
}

SparseOccupancy SparseOccupancy::of_points(const std::vector<Vec3>& points, double resolution_m) {
  // The lattice of occupancy_grid(): VoxelGrid(occupancy_box(points, r), r, 0), world-aligned (the
  // metric's voxel boundaries sit at multiples of r), each axis ceil(size / r) + 1 voxels.
  const Aabb box = occupancy_box(points, resolution_m);
  const Vec3 size = box.extent();
  Index3 dims;
  for (int k = 0; k < 3; ++k) dims[k] = std::max(1, static_cast<int>(std::ceil(size[k] / resolution_m)) + 1);
  SparseOccupancy out;
  out.init_lattice(box.min, resolution_m, dims);
  for (const Vec3& p : points) out.set(out.index_of(p));
  out.compute_distances();
  return out;
}

SparseOccupancy SparseOccupancy::of_grid(const VoxelGrid& grid) {
  SparseOccupancy out;
  out.init_lattice(grid.origin(), grid.resolution(), grid.dims());
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (grid.data()[k] != 0) out.set(grid.unlinear(k));
  out.compute_distances();
  return out;
}

}  // namespace fcplan
