#include "fcplan/geometry/airspace_voxels.hpp"

#include <algorithm>
#include <cmath>

namespace fcplan {
namespace {

// The voxel layers along one axis whose extent [o + k r, o + (k + 1) r] meets [lo, hi]: k in [first, last].
void layers_meeting(double origin, double res, int n, double lo, double hi, int& first, int& last) {
  first = std::max(0, static_cast<int>(std::floor((lo - origin) / res)));
  last = std::min(n - 1, static_cast<int>(std::ceil((hi - origin) / res)) - 1);
}

}  // namespace

std::size_t mark_airspace(VoxelGrid& grid, const Airspace& a, double home_z, double inflation_m) {
  const Index3 d = grid.dims();
  if (grid.size() == 0 || a.empty()) return 0;
  const double res = grid.resolution();
  const Vec3 o = grid.origin();
  auto& data = grid.data();
  std::size_t marked = 0;
  const auto mark_run = [&](int x, int y, int z0, int z1) {
    for (int z = std::max(z0, 0); z <= std::min(z1, d.z() - 1); ++z) {
      std::uint8_t& v = data[grid.linear({x, y, z})];
      marked += v == 0;
      v = 1;
    }
  };
  // Boxes: the voxels meeting the box grown by the inflation (its rounded corners taken square).
  for (const auto& b : a.keep_out_boxes_m) {
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k)
      layers_meeting(o[k], res, d[k], b[k] - inflation_m, b[k + 3] + inflation_m, lo[k], hi[k]);
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) mark_run(x, y, lo[2], hi[2]);
  }
  // Prisms, the fence and the ceiling are vertical: one planar test per column of voxels.
  int ceiling_first = d.z();
  if (a.ceiling_m) {
    const double top = home_z + *a.ceiling_m - inflation_m;  // voxels reaching above it are blocked
    ceiling_first = static_cast<int>(std::clamp(std::floor((top - o.z()) / res), 0.0, double(d.z())));
  }
  std::vector<std::array<int, 2>> prism_layers(a.keep_out_prisms.size());
  for (std::size_t i = 0; i < a.keep_out_prisms.size(); ++i)
    layers_meeting(o.z(), res, d.z(), a.keep_out_prisms[i].floor_m - inflation_m,
                   a.keep_out_prisms[i].ceiling_m + inflation_m, prism_layers[i][0], prism_layers[i][1]);
  for (int y = 0; y < d.y(); ++y)
    for (int x = 0; x < d.x(); ++x) {
      const std::array<double, 2> lo{o.x() + x * res, o.y() + y * res}, hi{lo[0] + res, lo[1] + res};
      const double cx = lo[0] + 0.5 * res, cy = lo[1] + 0.5 * res;
      if (!a.fence_m.empty() &&
          (!ring_contains(a.fence_m, cx, cy) || ring_rectangle_distance(a.fence_m, lo, hi) < inflation_m)) {
        mark_run(x, y, 0, d.z() - 1);
        continue;
      }
      mark_run(x, y, ceiling_first, d.z() - 1);
      for (std::size_t i = 0; i < a.keep_out_prisms.size(); ++i) {
        const Ring& ring = a.keep_out_prisms[i].polygon;
        if (ring_contains(ring, cx, cy) || ring_rectangle_distance(ring, lo, hi) < inflation_m)
          mark_run(x, y, prism_layers[i][0], prism_layers[i][1]);
      }
    }
  return marked;
}

std::size_t close_faces(VoxelGrid& grid, const std::array<std::array<bool, 2>, 3>& faces) {
  // Layer by layer, not voxel by voxel: a grown map holds tens of millions of voxels and its faces
  // a few hundred thousand.
  const Index3 d = grid.dims();
  std::size_t marked = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (!faces[axis][side] || d[axis] == 0) continue;
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      Index3 v;
      v[axis] = side == 0 ? 0 : d[axis] - 1;
      for (v[b] = 0; v[b] < d[b]; ++v[b])
        for (v[a] = 0; v[a] < d[a]; ++v[a]) {
          std::uint8_t& cell = grid.data()[grid.linear(v)];
          marked += cell == 0;
          cell = 1;
        }
    }
  return marked;
}

Aabb airspace_map_bounds(const Aabb& box, double reach_m, const Airspace& a, double home_z, double inflation_m,
                         double resolution_m) {
  Aabb out{box.min - Vec3::Constant(reach_m), box.max + Vec3::Constant(reach_m)};
  const double grow = inflation_m + resolution_m;
  if (!a.fence_m.empty()) {
    double lo[2] = {a.fence_m[0][0], a.fence_m[0][1]}, hi[2] = {lo[0], lo[1]};
    for (const auto& v : a.fence_m)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    for (int k = 0; k < 2; ++k) {
      out.min[k] = std::max(out.min[k], lo[k] - grow);
      out.max[k] = std::min(out.max[k], hi[k] + grow);
    }
  }
  if (a.ceiling_m) out.max.z() = std::min(out.max.z(), home_z + *a.ceiling_m + grow);
  out.min = out.min.cwiseMin(box.min);
  out.max = out.max.cwiseMax(box.max);
  return out;
}

bool airspace_reaches(const Airspace& a, const Aabb& box, double home_z) {
  const auto overlaps = [&](const Vec3& lo, const Vec3& hi) {
    return (lo.array() <= box.max.array()).all() && (hi.array() >= box.min.array()).all();
  };
  for (const auto& b : a.keep_out_boxes_m)
    if (overlaps(Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5]))) return true;
  for (const KeepOutPrism& p : a.keep_out_prisms) {
    Vec3 lo(p.polygon[0][0], p.polygon[0][1], p.floor_m), hi(lo.x(), lo.y(), p.ceiling_m);
    for (const auto& v : p.polygon)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    if (overlaps(lo, hi)) return true;
  }
  if (!a.fence_m.empty()) {
    const std::array<double, 2> lo{box.min.x(), box.min.y()}, hi{box.max.x(), box.max.y()};
    if (!ring_contains(a.fence_m, lo[0], lo[1]) || ring_rectangle_distance(a.fence_m, lo, hi) == 0.0) return true;
  }
  return a.ceiling_m && box.max.z() >= home_z + *a.ceiling_m;
}

}  // namespace fcplan
