// The occupancy of a cloud at one bit per voxel: the same voxels, origin and indexing as
// occupancy_grid (geometry/visibility.hpp), stored in 4x4x4 bricks of one 64-bit word each.
// Why: at the evaluation's 0.2 m a benchmark scene's box holds 1e7-3e7 voxels; the byte grid costs
// 25 MB to zero and fault in (a few hundred ms on a loaded virtual machine), the bits 8 times less,
// and a brick keeps a ray's neighbouring voxels in one cache line. Read-only once built; thread safe.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

class OccupancyBits {
 public:
  OccupancyBits() = default;
  // The voxels (of the world-aligned grid of `resolution_m`) that contain one of `points`.
  OccupancyBits(const std::vector<Vec3>& points, double resolution_m);

  double resolution() const { return resolution_; }
  const Vec3& origin() const { return origin_; }  // the min corner of voxel (0, 0, 0)
  const Index3& dims() const { return dims_; }    // in voxels, multiples of 4

  // The same arithmetic as VoxelGrid::index_of, so that both give the same voxel for every point.
  Index3 index_of(const Vec3& p) const {
    const Vec3 g = (p - origin_) / resolution_;
    return {static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
            static_cast<int>(std::floor(g.z()))};
  }
  // 1 when voxel `i` is occupied; voxels outside the grid are free.
  std::uint8_t get(const Index3& i) const {
    if (i.x() < 0 || i.y() < 0 || i.z() < 0 || i.x() >= dims_.x() || i.y() >= dims_.y() || i.z() >= dims_.z())
      return 0;
    return static_cast<std::uint8_t>((words_[brick_of(i)] >> bit_of(i)) & 1u);
  }
  std::size_t occupied() const;

  // line_of_sight (geometry/visibility.hpp) on these bits: the same walk, voxel for voxel
  // (traverse_segment's crossings, accumulated the same way, from the point toward the eye), with
  // the indices kept in plain integers. The coverage metric makes one such walk per point a pose
  // might see until some pose sees it: on the 5-million-point MBS, most of its time.
  bool line_of_sight(const Vec3& eye, const Vec3& point) const;

 private:
  std::size_t brick_of(const Index3& i) const {
    return (static_cast<std::size_t>(i.z() >> 2) * bricks_.y() + static_cast<std::size_t>(i.y() >> 2)) * bricks_.x() +
           static_cast<std::size_t>(i.x() >> 2);
  }
  static int bit_of(const Index3& i) { return (i.x() & 3) | ((i.y() & 3) << 2) | ((i.z() & 3) << 4); }

  double resolution_ = 1.0;
  Vec3 origin_ = Vec3::Zero();
  Index3 dims_ = Index3::Zero();
  Index3 bricks_ = Index3::Zero();
  std::vector<std::uint64_t> words_;
};

}  // namespace fcplan
