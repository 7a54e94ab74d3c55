#include "fcplan/trajectory/corridor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace fcplan {
namespace {

Aabb box_of_voxels(const VoxelGrid& grid, const Index3& lo, const Index3& hi) {
  Aabb box;
  box.min = grid.origin() + lo.cast<double>() * grid.resolution();
  box.max = grid.origin() + (hi + Index3::Ones()).cast<double>() * grid.resolution();
  return box;
}

// Grows [lo, hi] one layer at a time on each of the six faces in turn: round-robin keeps the box
// balanced around the stretch instead of running along the first free direction.
void grow(const VoxelGrid& grid, Index3& lo, Index3& hi, int max_layers) {
  std::array<bool, 6> open;
  open.fill(true);
  for (int layer = 0; layer < max_layers; ++layer) {
    bool any = false;
    for (int face = 0; face < 6; ++face) {
      if (!open[face]) continue;
      const int axis = face / 2;
      const bool upper = face % 2 == 1;
      Index3 layer_lo = lo, layer_hi = hi;
      if (upper) layer_lo[axis] = layer_hi[axis] = hi[axis] + 1;
      else layer_lo[axis] = layer_hi[axis] = lo[axis] - 1;
      if (voxels_free(grid, layer_lo, layer_hi)) {
        (upper ? hi : lo)[axis] = layer_lo[axis];
        any = true;
      } else {
        open[face] = false;
      }
    }
    if (!any) break;
  }
}

// Halves a -> b until each part's bounding voxels are free or the part is no longer than a voxel.
// A short part whose box still touches inflated voxels is kept as its own unmoving bounding box:
// "tight" when the voxels the segment itself crosses are free (it grazes a corner), "blocked" when
// they are not.
void split(const Vec3& a, const Vec3& b, const VoxelGrid& grid, const CorridorOptions& options, int depth,
           std::vector<CorridorSegment>& out) {
  const Index3 lo = grid.index_of(a.cwiseMin(b));
  const Index3 hi = grid.index_of(a.cwiseMax(b));
  if (voxels_free(grid, lo, hi)) {
    Index3 glo = lo, ghi = hi;
    grow(grid, glo, ghi, static_cast<int>(std::floor(options.max_growth_m / grid.resolution())));
    Aabb box = box_of_voxels(grid, glo, ghi);
    // Cut at the floor, but never above the stretch itself.
    box.min.z() = std::max(box.min.z(), std::min(options.floor_z, std::min(a.z(), b.z())));
    out.push_back({a, b, box, false});
    return;
  }
  if (depth >= options.max_split_depth || (b - a).norm() <= grid.resolution()) {
    const bool crosses = !traverse_segment(grid, a, b, [&](const Index3& i) { return grid.get(i) == 0; });
    out.push_back({a, b, Aabb{a.cwiseMin(b), a.cwiseMax(b)}, crosses});
    return;
  }
  const Vec3 mid = 0.5 * (a + b);
  split(a, mid, grid, options, depth + 1, out);
  split(mid, b, grid, options, depth + 1, out);
}

}  // namespace

bool voxels_free(const VoxelGrid& grid, const Index3& lo, const Index3& hi) {
  const Index3 top = grid.dims() - Index3::Ones();
  const Index3 l = lo.cwiseMax(Index3::Zero());
  const Index3 h = hi.cwiseMin(top);
  for (int z = l.z(); z <= h.z(); ++z)
    for (int y = l.y(); y <= h.y(); ++y) {
      const std::size_t row = grid.linear(Index3(l.x(), y, z));
      for (int x = 0; x <= h.x() - l.x(); ++x)
        if (grid.data()[row + static_cast<std::size_t>(x)]) return false;
    }
  return true;
}

std::vector<CorridorSegment> build_corridors(const Vec3& a, const Vec3& b, const VoxelGrid& inflated,
                                             const CorridorOptions& options) {
  std::vector<CorridorSegment> parts;
  split(a, b, inflated, options, 0, parts);
  // A run of blocked parts becomes one: it is reported either way, and one box keeps the piece count
  // (and the optimiser's work) from growing with the length of the collision.
  std::vector<CorridorSegment> out;
  for (const CorridorSegment& part : parts) {
    if (part.blocked && !out.empty() && out.back().blocked) {
      CorridorSegment& run = out.back();
      run.b = part.b;
      run.box = Aabb{run.box.min.cwiseMin(part.box.min), run.box.max.cwiseMax(part.box.max)};
    } else {
      out.push_back(part);
    }
  }
  return out;
}

bool in_box(const Aabb& box, const Vec3& p, double tolerance_m) {
  return box_excursion(box, p) <= tolerance_m;
}

double box_excursion(const Aabb& box, const Vec3& p) {
  const Vec3 below = (box.min - p).cwiseMax(0.0);
  const Vec3 above = (p - box.max).cwiseMax(0.0);
  return (below + above).norm();
}

}  // namespace fcplan
