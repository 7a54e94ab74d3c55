#include "fcplan/geometry/voxel_grid.hpp"

#include <algorithm>
#include <cmath>

#include "fcplan/core/error.hpp"

namespace fcplan {

VoxelGrid::VoxelGrid(const Aabb& box, double resolution_m, double padding_m) : resolution_(resolution_m) {
  if (!(resolution_m > 0.0)) throw PlanningError("voxel grid resolution must be > 0");
  origin_ = box.min - Vec3::Constant(padding_m);
  const Vec3 size = box.extent() + Vec3::Constant(2.0 * padding_m);
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(size[k] / resolution_m)) + 1);
  const double cells = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (cells > 2.0e9)
    throw PlanningError("voxel grid of " + std::to_string(dims_.x()) + " x " + std::to_string(dims_.y()) +
                        " x " + std::to_string(dims_.z()) +
                        " voxels is too large; raise the map resolution or check the cloud's units");
  data_.assign(static_cast<std::size_t>(cells), 0);
}

Index3 VoxelGrid::index_of(const Vec3& p) const {
  // The same index as std::floor for any coordinate within the int range, as a grid index must be.
  const Vec3 g = (p - origin_) / resolution_;
  return {floor_int(g.x()), floor_int(g.y()), floor_int(g.z())};
}

Vec3 VoxelGrid::centre_of(const Index3& i) const {
  return origin_ + (i.cast<double>() + Vec3::Constant(0.5)) * resolution_;
}

int VoxelGrid::first_layer_at_or_above(double z) const {
  // Centre of layer k: origin + (k + 0.5) resolution.
  const double k = std::ceil((z - origin_.z()) / resolution_ - 0.5);
  return static_cast<int>(std::clamp(k, -1.0e9, 1.0e9));
}

Index3 VoxelGrid::unlinear(std::size_t k) const {
  const int x = static_cast<int>(k % dims_.x());
  k /= dims_.x();
  const int y = static_cast<int>(k % dims_.y());
  const int z = static_cast<int>(k / dims_.y());
  return {x, y, z};
}

void VoxelGrid::mark_points(const std::vector<Vec3>& points, std::uint8_t value) {
  for (const Vec3& p : points) set(index_of(p), value);
}

VoxelGrid VoxelGrid::inflated(double radius_m) const {
  VoxelGrid out = *this;
  const int r = static_cast<int>(std::ceil(radius_m / resolution_));
  std::vector<Index3> offsets;
  for (int z = -r; z <= r; ++z)
    for (int y = -r; y <= r; ++y)
      for (int x = -r; x <= r; ++x)
        {
          // Conservative: the gap between the two cubes (not their centres) is within the radius.
          const Vec3 gap(std::max(0, std::abs(x) - 1), std::max(0, std::abs(y) - 1), std::max(0, std::abs(z) - 1));
          if (gap.norm() * resolution_ <= radius_m + 1e-9) offsets.emplace_back(x, y, z);
        }
  if (offsets.size() == static_cast<std::size_t>((2 * r + 1) * (2 * r + 1) * (2 * r + 1))) {
    // The whole cube (a radius under one voxel and a half, the drone's at 0.4 m): a box dilation,
    // one pass per axis over the flat array (neighbours at a stride: loops that vectorise), instead
    // of the cube's offsets set around every voxel.
    const long nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
    const long strides[3] = {1, nx, nx * ny}, extents[3] = {nx, ny, nz};
    const long n = static_cast<long>(data_.size());
    LargeVector<std::uint8_t> a(data_.size()), b(data_.size());  // fresh pages fault slowly: docs in large_buffer.hpp
    for (long k = 0; k < n; ++k) a[k] = data_[k] != 0;
    for (int axis = 0; axis < 3; ++axis) {
      // The array as blocks of `extent` lines of `s` voxels along the axis: within a block, a line
      // takes the ones `d` lines before and after it, two contiguous ranges.
      const long s = strides[axis], extent = extents[axis], block = s * extent;
      std::copy(a.begin(), a.end(), b.begin());
      for (long d = 1; d <= r && d < extent; ++d)
        for (long base = 0; base < n; base += block) {
          std::uint8_t* const out_block = b.data() + base;
          const std::uint8_t* const in_block = a.data() + base;
          const long length = (extent - d) * s, off = d * s;
          for (long k = 0; k < length; ++k) out_block[k + off] |= in_block[k];
          for (long k = 0; k < length; ++k) out_block[k] |= in_block[k + off];
        }
      a.swap(b);
    }
    for (long k = 0; k < n; ++k)
      if (out.data_[k] == 0) out.data_[k] = a[k];
    return out;
  }
  for (std::size_t k = 0; k < data_.size(); ++k) {
    if (!data_[k]) continue;
    const Index3 c = unlinear(k);
    for (const Index3& o : offsets) out.set(c + o, 1);
  }
  return out;
}

}  // namespace fcplan
