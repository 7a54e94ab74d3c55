// The surface model that viewpoints cover (paper V: "voxels covered by each viewpoint"): the
// occupied voxels of the volumetric map, each weighted by the cloud points it holds, so that
// covering units weighted by points is the coverage metric's share of points seen. A unit counts as
// seen when its representative point (the cloud point nearest the unit's centroid) is seen.
//
// Units are numbered cell by cell (cells of 8 x 8 x 8 map voxels) so that a frustum query visits
// only the cells it overlaps and yields ascending unit ids.
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {

class SurfaceUnits {
 public:
  static constexpr int kCellVoxels = 8;  // map voxels per cell side

  SurfaceUnits() = default;
  // Groups `points` by the voxels of `lattice` (only its origin, resolution and dims are used).
  SurfaceUnits(const std::vector<Vec3>& points, const VoxelGrid& lattice);

  std::size_t size() const { return rep_.size(); }
  // The lattice: unit voxel v spans origin + res * [v, v + 1).
  const Vec3& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  std::size_t point_count() const { return point_order_.size(); }
  // The cloud point that stands for unit u in visibility tests.
  std::uint32_t rep(std::size_t u) const { return rep_[u]; }
  // Cloud points in unit u.
  std::uint32_t weight(std::size_t u) const { return unit_begin_[u + 1] - unit_begin_[u]; }
  const std::uint32_t* points_begin(std::size_t u) const { return point_order_.data() + unit_begin_[u]; }
  const std::uint32_t* points_end(std::size_t u) const { return point_order_.data() + unit_begin_[u + 1]; }
  Index3 voxel(std::size_t u) const;
  // The unit at map voxel v, or -1 when v holds no points.
  long find(const Index3& v) const;

  // Coarse cells: their lattice and the units in each.
  const Index3& cell_dims() const { return cell_dims_; }
  double cell_size() const { return resolution_ * kCellVoxels; }
  Vec3 cell_min(const Index3& c) const { return origin_ + c.cast<double>() * cell_size(); }
  std::size_t cell_linear(const Index3& c) const {
    return (static_cast<std::size_t>(c.z()) * cell_dims_.y() + c.y()) * cell_dims_.x() + c.x();
  }
  std::uint32_t cell_begin(std::size_t cell) const { return cell_begin_[cell]; }
  std::uint32_t cell_end(std::size_t cell) const { return cell_begin_[cell + 1]; }
  // The cell range [lo, hi] (inclusive, clamped to the grid) that an axis-aligned box overlaps;
  // false when it overlaps none.
  bool cells_overlapping(const Vec3& box_min, const Vec3& box_max, Index3& lo, Index3& hi) const;

  // Whether any cloud point lies within `radius_m` of p (exact, over the cells near p).
  bool any_point_within(const std::vector<Vec3>& points, const Vec3& p, double radius_m) const;

  // A unit normal of the surface at unit u: the least principal axis of the points of the units
  // within `reach` voxels (grown to reach + 1 when too few points), unoriented. From the units'
  // moments: its cost does not grow with the points a unit holds.
  Vec3 normal(std::size_t u, int reach = 1) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double resolution_ = 1.0;
  Index3 dims_ = Index3::Zero();
  Index3 cell_dims_ = Index3::Zero();
  std::vector<std::uint32_t> cell_begin_;   // per cell + 1: first unit
  std::vector<std::uint32_t> unit_key_;     // per unit: cell * 512 + voxel within the cell
  std::vector<std::uint32_t> unit_begin_;   // per unit + 1: first entry of point_order_
  std::vector<std::uint32_t> point_order_;  // cloud point indices grouped by unit
  std::vector<std::uint32_t> rep_;          // per unit: representative cloud point
  // Per unit: the sum and the sums of products (xx, xy, xz, yy, yz, zz) of its points' offsets
  // from the lattice's origin (at most the scene's size: the covariance keeps as many digits as
  // from the points' own coordinates).
  struct Moments {
    double sum[3] = {0, 0, 0};
    double outer[6] = {0, 0, 0, 0, 0, 0};
  };
  std::vector<Moments> moments_;
};

}  // namespace fcplan
