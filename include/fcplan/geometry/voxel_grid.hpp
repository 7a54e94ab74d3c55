// A dense voxel grid over an axis-aligned box, one byte per voxel. At the scale of the benchmark
// scenes (100 m at 0.2 m is 5e5 x 0.13e3 voxels at worst, a few MB) a flat array beats any octree.
// Voxels outside the box read as 0 (free). Reads are thread safe; writes are not.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcplan/core/large_buffer.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan {

using Index3 = Eigen::Vector3i;

// floor(x) and ceil(x) for |x| < 2^31, through an integer conversion: the baseline x86-64 has no
// rounding instruction, and std::floor / std::ceil cost a library sequence each (grid indices, and
// a line of sight makes six floors and up to a few ceils).
inline int floor_int(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
inline int ceil_int(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

class VoxelGrid {
 public:
  VoxelGrid() = default;
  // A grid covering `box` grown by `padding_m` on every side, with cubic voxels of `resolution_m`.
  VoxelGrid(const Aabb& box, double resolution_m, double padding_m);

  double resolution() const { return resolution_; }
  const Vec3& origin() const { return origin_; }  // the min corner of voxel (0, 0, 0)
  const Index3& dims() const { return dims_; }
  std::size_t size() const { return data_.size(); }

  Index3 index_of(const Vec3& p) const;
  Vec3 centre_of(const Index3& i) const;
  bool inside(const Index3& i) const {
    return i.x() >= 0 && i.y() >= 0 && i.z() >= 0 && i.x() < dims_.x() && i.y() < dims_.y() &&
           i.z() < dims_.z();
  }
  std::size_t linear(const Index3& i) const {
    return (static_cast<std::size_t>(i.z()) * dims_.y() + i.y()) * dims_.x() + i.x();
  }
  Index3 unlinear(std::size_t k) const;
  // The lowest layer (z index, possibly outside the grid) whose voxel centres lie at or above z.
  int first_layer_at_or_above(double z) const;

  std::uint8_t get(const Index3& i) const { return inside(i) ? data_[linear(i)] : 0; }
  std::uint8_t at(const Vec3& p) const { return get(index_of(p)); }
  void set(const Index3& i, std::uint8_t value) {
    if (inside(i)) data_[linear(i)] = value;
  }
  const LargeVector<std::uint8_t>& data() const { return data_; }
  LargeVector<std::uint8_t>& data() { return data_; }

  // Sets every voxel that contains one of `points` to `value`.
  void mark_points(const std::vector<Vec3>& points, std::uint8_t value = 1);

  // A copy in which every voxel that has any point within `radius_m` of any point of a non-zero
  // voxel is set to 1 (a conservative dilation; used for the drone-radius safety map).
  VoxelGrid inflated(double radius_m) const;

 private:
  double resolution_ = 1.0;
  Vec3 origin_ = Vec3::Zero();
  Index3 dims_ = Index3::Zero();
  LargeVector<std::uint8_t> data_;
};

// Amanatides-Woo traversal of the voxels that the segment a -> b crosses, in order from a.
// `visit(const Index3&)` returns true to continue, false to stop; the function returns false when
// the visitor stopped it. Voxels outside the grid are visited too (the visitor decides).
// `Grid` is a VoxelGrid or any grid with the same `origin()` and `resolution()`.
template <class Grid, class Visitor>
bool traverse_segment(const Grid& grid, const Vec3& a, const Vec3& b, Visitor&& visit);

}  // namespace fcplan

#include "fcplan/geometry/voxel_traversal.ipp"
