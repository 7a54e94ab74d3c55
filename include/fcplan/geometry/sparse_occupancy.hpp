// A compact occupancy grid: exactly the voxels of occupancy_grid(points, resolution_m)
// (geometry/visibility.hpp, the coverage metric's occlusion grid), stored as 8 x 8 x 8 bit bricks
// behind a coarse block table instead of one byte per voxel.
//
// Why: at 0.2 m the dense grid of the Pipe scene is 27 M bytes, and on the benchmark machine
// touching fresh memory costs several ms per MB; the bricks of the same occupancy take well under
// 1 MB and stay in cache during visibility queries. Reads are thread safe.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdint>
#include <vector>

#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

class SparseOccupancy {
 public:
  SparseOccupancy() = default;
  // The occupancy of `points` on the voxel lattice that occupancy_grid(points, resolution_m) uses
  // (its origin, resolution and dimensions, so index_of and get agree voxel for voxel).
  static SparseOccupancy of_points(const std::vector<Vec3>& points, double resolution_m);
  // The non-zero voxels of a dense grid, on its lattice.
  static SparseOccupancy of_grid(const VoxelGrid& grid);

  double resolution() const { return resolution_; }
  const Vec3& origin() const { return origin_; }
  const Index3& dims() const { return dims_; }
  std::size_t brick_count() const { return bricks_.size(); }

  Index3 index_of(const Vec3& p) const {
    // The same arithmetic as VoxelGrid::index_of.
    const Vec3 g = (p - origin_) / resolution_;
    return {floor_int(g.x()), floor_int(g.y()), floor_int(g.z())};
  }
  bool inside(const Index3& i) const {
    return i.x() >= 0 && i.y() >= 0 && i.z() >= 0 && i.x() < dims_.x() && i.y() < dims_.y() && i.z() < dims_.z();
  }
  static constexpr int kBlockShift = 3;     // blocks of 8 x 8 x 8 voxels
  static constexpr int kMaxFreeRadius = 7;  // the block distance field is capped here

  // What a ray walk needs to know about the block it is in: the block's bits when it holds points;
  // otherwise a box of free voxels around it (the blocks nearer than the nearest block holding
  // points, by the Chebyshev block distance), which the walk may cross in one jump.
  struct BlockView {
    Index3 block = Index3::Constant(std::numeric_limits<int>::min());
    const std::uint64_t* bits = nullptr;  // null: the block is free
    Index3 free_lo, free_hi;              // voxel box, when bits is null
    bool holds(const Index3& v) const {
      return (v.x() >> kBlockShift) == block.x() && (v.y() >> kBlockShift) == block.y() &&
             (v.z() >> kBlockShift) == block.z();
    }
    bool occupied(const Index3& v) const {
      const int bit = ((v.z() & 7) << 6) | ((v.y() & 7) << 3) | (v.x() & 7);
      return (bits[bit >> 6] >> (bit & 63)) & 1u;
    }
  };
  // The view of the block holding voxel v: one table read inside the grid (the walks' inner loop).
  void view(const Index3& v, BlockView& out) const {
    const int bx = v.x() >> kBlockShift, by = v.y() >> kBlockShift, bz = v.z() >> kBlockShift;
    out.block = Index3(bx, by, bz);
    if (static_cast<unsigned>(bx) >= static_cast<unsigned>(blocks_.x()) ||
        static_cast<unsigned>(by) >= static_cast<unsigned>(blocks_.y()) ||
        static_cast<unsigned>(bz) >= static_cast<unsigned>(blocks_.z())) {
      view_outside(out);
      return;
    }
    const std::uint32_t e = table_[block_linear(bx, by, bz)];
    if (e < kFree) {
      out.bits = bricks_[e].data();
      return;
    }
    free_box(out, static_cast<int>(e - kFree));
  }
  // 1 for an occupied voxel, 0 for a free one or one outside the grid (as VoxelGrid::get).
  std::uint8_t get(const Index3& i) const {
    if (!inside(i)) return 0;
    const std::uint32_t b = table_[block_linear(i.x() >> 3, i.y() >> 3, i.z() >> 3)];
    if (b >= kFree) return 0;
    const int bit = ((i.z() & 7) << 6) | ((i.y() & 7) << 3) | (i.x() & 7);
    return static_cast<std::uint8_t>((bricks_[b][bit >> 6] >> (bit & 63)) & 1u);
  }

 private:
  // A table entry below kFree is a brick index; kFree + r marks a block without points whose
  // blocks within Chebyshev distance r are all free (r = the distance to a block with points - 1).
  static constexpr std::uint32_t kFree = 0xFFFFFF00u;
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;  // a block without points, before compute_distances
  using Brick = std::array<std::uint64_t, 8>;  // 512 bits: x fastest, then y, then z

  void init_lattice(const Vec3& origin, double resolution, const Index3& dims);
  void set(const Index3& i);
  std::size_t block_linear(int bx, int by, int bz) const {
    return (static_cast<std::size_t>(bz) * blocks_.y() + by) * blocks_.x() + bx;
  }

  double resolution_ = 1.0;
  Vec3 origin_ = Vec3::Zero();
  Index3 dims_ = Index3::Zero();
  Index3 blocks_ = Index3::Zero();
  void compute_distances();
  // The view of a block outside the table (out.block set).
  void view_outside(BlockView& out) const;
  // Marks out's block free, with the blocks within r of it.
  static void free_box(BlockView& out, int r) {
    out.bits = nullptr;
    for (int k = 0; k < 3; ++k) {
      out.free_lo[k] = (out.block[k] - r) * (1 << kBlockShift);
      out.free_hi[k] = (out.block[k] + r + 1) * (1 << kBlockShift) - 1;
    }
  }

  std::vector<std::uint32_t> table_;  // per 8^3 block: brick index, or kFree + its free radius
  std::vector<Brick> bricks_;
};

}  // namespace fcplan
