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
  // floor by an integer conversion (the baseline x86-64 has no rounding instruction); the same
  // index for any coordinate within the int range, as a grid index must be.
  const Vec3 g = (p - origin_) / resolution_;
  const auto down = [](double x) {
    const int i = static_cast<int>(x);
    return i - (x < i);
  };
  return {down(g.x()), down(g.y()), down(g.z())};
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
    // one pass per axis over whole rows, instead of the cube's offsets set around every voxel.
    const std::size_t nx = dims_.x(), ny = dims_.y(), nz = dims_.z(), plane = nx * ny;
    std::vector<std::uint8_t> a(data_.size()), b(data_.size());
    for (std::size_t k = 0; k < data_.size(); ++k) a[k] = data_[k] != 0;
    for (std::size_t row = 0; row < ny * nz; ++row)  // along x
      for (std::size_t x = 0; x < nx; ++x) {
        std::uint8_t v = 0;
        for (std::size_t q = x > static_cast<std::size_t>(r) ? x - r : 0; q <= std::min(nx - 1, x + r); ++q) v |= a[row * nx + q];
        b[row * nx + x] = v;
      }
    for (std::size_t z = 0; z < nz; ++z)  // along y, row by row
      for (std::size_t y = 0; y < ny; ++y) {
        std::uint8_t* dst = a.data() + z * plane + y * nx;
        std::fill(dst, dst + nx, std::uint8_t{0});
        for (std::size_t q = y > static_cast<std::size_t>(r) ? y - r : 0; q <= std::min(ny - 1, y + r); ++q) {
          const std::uint8_t* src = b.data() + z * plane + q * nx;
          for (std::size_t x = 0; x < nx; ++x) dst[x] |= src[x];
        }
      }
    for (std::size_t z = 0; z < nz; ++z) {  // along z, plane by plane
      std::uint8_t* dst = b.data() + z * plane;
      std::fill(dst, dst + plane, std::uint8_t{0});
      for (std::size_t q = z > static_cast<std::size_t>(r) ? z - r : 0; q <= std::min(nz - 1, z + r); ++q) {
        const std::uint8_t* src = a.data() + q * plane;
        for (std::size_t k = 0; k < plane; ++k) dst[k] |= src[k];
      }
    }
    for (std::size_t k = 0; k < data_.size(); ++k)
      if (out.data_[k] == 0) out.data_[k] = b[k];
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
