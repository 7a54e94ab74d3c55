#include "fcplan/viewpoints/surface_units.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <limits>

namespace fcplan {
namespace {

constexpr int kShift = 3;  // log2(kCellVoxels)
constexpr int kMask = SurfaceUnits::kCellVoxels - 1;

std::uint32_t local_key(const Index3& v) {
  return static_cast<std::uint32_t>(((v.z() & kMask) << (2 * kShift)) | ((v.y() & kMask) << kShift) | (v.x() & kMask));
}

}  // namespace

SurfaceUnits::SurfaceUnits(const std::vector<Vec3>& points, const VoxelGrid& lattice)
    : origin_(lattice.origin()), resolution_(lattice.resolution()), dims_(lattice.dims()) {
  for (int k = 0; k < 3; ++k) cell_dims_[k] = (dims_[k] + kMask) >> kShift;
  const std::size_t cells = static_cast<std::size_t>(cell_dims_.x()) * cell_dims_.y() * cell_dims_.z();

  // Each point's key: its cell, then its voxel within the cell (points outside the lattice are left
  // out), so that units come out numbered cell by cell.
  std::vector<std::uint32_t> key(points.size());
  std::vector<std::uint32_t> count(cells + 1, 0);
  constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Index3 v = lattice.index_of(points[i]);
    if (!lattice.inside(v)) {
      key[i] = kOutside;
      continue;
    }
    const std::size_t c = cell_linear(Index3(v.x() >> kShift, v.y() >> kShift, v.z() >> kShift));
    key[i] = static_cast<std::uint32_t>(c << (3 * kShift)) | local_key(v);
    ++count[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  // A radix sort: by the voxel within the cell, then (stably) by cell, so that points end up by
  // cell, by voxel, and in input order within a voxel (the result is deterministic).
  constexpr std::uint32_t kLocal = 1u << (3 * kShift);
  std::vector<std::uint32_t> by_local;
  by_local.reserve(count[cells]);
  {
    std::vector<std::uint32_t> start(kLocal + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (key[i] != kOutside) ++start[(key[i] & (kLocal - 1)) + 1];
    for (std::uint32_t l = 0; l < kLocal; ++l) start[l + 1] += start[l];
    by_local.resize(count[cells]);
    for (std::size_t i = 0; i < points.size(); ++i)
      if (key[i] != kOutside) by_local[start[key[i] & (kLocal - 1)]++] = static_cast<std::uint32_t>(i);
  }
  point_order_.resize(count[cells]);
  {
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (const std::uint32_t i : by_local) point_order_[fill[key[i] >> (3 * kShift)]++] = i;
  }
  cell_begin_.assign(cells + 1, 0);
  unit_begin_.clear();
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint32_t k = count[c]; k < count[c + 1]; ++k)
      if (k == count[c] || key[point_order_[k]] != key[point_order_[k - 1]]) {
        unit_begin_.push_back(k);
        unit_key_.push_back(key[point_order_[k]]);
      }
    cell_begin_[c + 1] = static_cast<std::uint32_t>(unit_begin_.size());
  }
  unit_begin_.push_back(static_cast<std::uint32_t>(point_order_.size()));

  // The representative: the unit's point nearest its centroid (first in input order on ties). The
  // moments about the lattice's origin, for normals.
  rep_.resize(unit_key_.size());
  moments_.resize(unit_key_.size());
  for (std::size_t u = 0; u < unit_key_.size(); ++u) {
    Moments& m = moments_[u];
    for (auto p = points_begin(u); p != points_end(u); ++p) {
      const Vec3 q = points[*p] - origin_;
      for (int k = 0; k < 3; ++k) m.sum[k] += q[k];
      m.outer[0] += q.x() * q.x();
      m.outer[1] += q.x() * q.y();
      m.outer[2] += q.x() * q.z();
      m.outer[3] += q.y() * q.y();
      m.outer[4] += q.y() * q.z();
      m.outer[5] += q.z() * q.z();
    }
    Vec3 centroid = Vec3::Zero();
    for (auto p = points_begin(u); p != points_end(u); ++p) centroid += points[*p];
    centroid /= weight(u);
    double best = std::numeric_limits<double>::infinity();
    for (auto p = points_begin(u); p != points_end(u); ++p) {
      const double d = (points[*p] - centroid).squaredNorm();
      if (d < best) {
        best = d;
        rep_[u] = *p;
      }
    }
  }
}

Index3 SurfaceUnits::voxel(std::size_t u) const {
  const std::uint32_t key = unit_key_[u];
  std::size_t c = key >> (3 * kShift);
  const int cx = static_cast<int>(c % cell_dims_.x());
  c /= cell_dims_.x();
  const int cy = static_cast<int>(c % cell_dims_.y());
  const int cz = static_cast<int>(c / cell_dims_.y());
  const int l = static_cast<int>(key & ((1u << (3 * kShift)) - 1));
  return {(cx << kShift) | (l & kMask), (cy << kShift) | ((l >> kShift) & kMask), (cz << kShift) | (l >> (2 * kShift))};
}

long SurfaceUnits::find(const Index3& v) const {
  for (int k = 0; k < 3; ++k)
    if (v[k] < 0 || v[k] >= dims_[k]) return -1;
  const std::size_t c = cell_linear(Index3(v.x() >> kShift, v.y() >> kShift, v.z() >> kShift));
  const std::uint32_t key = static_cast<std::uint32_t>(c << (3 * kShift)) | local_key(v);
  const auto first = unit_key_.begin() + cell_begin_[c], last = unit_key_.begin() + cell_begin_[c + 1];
  const auto it = std::lower_bound(first, last, key);
  return it != last && *it == key ? static_cast<long>(it - unit_key_.begin()) : -1;
}

bool SurfaceUnits::cells_overlapping(const Vec3& box_min, const Vec3& box_max, Index3& lo, Index3& hi) const {
  const double cs = cell_size();
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, static_cast<int>(std::floor((box_min[k] - origin_[k]) / cs)));
    hi[k] = std::min(cell_dims_[k] - 1, static_cast<int>(std::floor((box_max[k] - origin_[k]) / cs)));
    if (lo[k] > hi[k]) return false;
  }
  return true;
}

bool SurfaceUnits::any_point_within(const std::vector<Vec3>& points, const Vec3& p, double radius_m) const {
  Index3 lo, hi;
  if (!cells_overlapping(p - Vec3::Constant(radius_m), p + Vec3::Constant(radius_m), lo, hi)) return false;
  const double r2 = radius_m * radius_m;
  const auto nearest_sq = [&](const Vec3& bmin, double side) {
    return (p.cwiseMax(bmin).cwiseMin(bmin + Vec3::Constant(side)) - p).squaredNorm();
  };
  // Cell by cell, then unit by unit: a unit's voxel holds all its points (at least one), so a voxel
  // wholly within the ball answers yes and one wholly outside it is passed over; only the voxels
  // the sphere cuts have their points tested. The answer is the points' own, at a cost set by the
  // voxels.
  for (int cz = lo.z(); cz <= hi.z(); ++cz)
    for (int cy = lo.y(); cy <= hi.y(); ++cy)
      for (int cx = lo.x(); cx <= hi.x(); ++cx) {
        const Index3 cell(cx, cy, cz);
        const std::size_t c = cell_linear(cell);
        if (cell_begin_[c] == cell_begin_[c + 1] || nearest_sq(cell_min(cell), cell_size()) > r2) continue;
        for (std::uint32_t u = cell_begin_[c]; u < cell_begin_[c + 1]; ++u) {
          const std::uint32_t local = unit_key_[u] & ((1u << (3 * kShift)) - 1);
          const Index3 v((cx << kShift) | static_cast<int>(local & kMask), (cy << kShift) | static_cast<int>((local >> kShift) & kMask),
                         (cz << kShift) | static_cast<int>(local >> (2 * kShift)));
          const Vec3 vmin = origin_ + v.cast<double>() * resolution_;
          if (nearest_sq(vmin, resolution_) > r2) continue;
          const Vec3 far = (p - vmin).cwiseAbs().cwiseMax((p - vmin - Vec3::Constant(resolution_)).cwiseAbs());
          if (far.squaredNorm() <= r2) return true;
          for (auto q = points_begin(u); q != points_end(u); ++q)
            if ((points[*q] - p).squaredNorm() <= r2) return true;
        }
      }
  return false;
}

Vec3 SurfaceUnits::normal(std::size_t u, int reach) const {
  const Index3 centre = voxel(u);
  std::array<long, 343> small;  // up to r = 3 without a heap allocation
  std::vector<long> large;
  for (int r = reach;; ++r) {
    // The units of the (2r+1)^3 voxels around the centre, by offset: found by scanning the few
    // cells the box overlaps (a cell's unit keys hold the voxel within it) where they hold few
    // units, instead of one binary search per voxel (Pipe's sparse cloud needs r = 2 for most
    // units: 125 searches each).
    const int side = 2 * r + 1;
    const std::size_t slots = static_cast<std::size_t>(side) * side * side;
    if (slots > small.size()) large.resize(slots);
    long* const slot = slots > small.size() ? large.data() : small.data();
    std::fill(slot, slot + slots, -1L);
    Index3 lo, hi, clo, chi;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::max(0, centre[k] - r);
      hi[k] = std::min(dims_[k] - 1, centre[k] + r);
      clo[k] = lo[k] >> kShift;
      chi[k] = hi[k] >> kShift;
    }
    // Where the cells hold many units (a dense cloud needs only r = 1), one search per voxel is
    // the cheaper way to the same slots.
    std::size_t in_cells = 0;
    for (int cz = clo.z(); cz <= chi.z(); ++cz)
      for (int cy = clo.y(); cy <= chi.y(); ++cy)
        for (int cx = clo.x(); cx <= chi.x(); ++cx) {
          const std::size_t c = cell_linear(Index3(cx, cy, cz));
          in_cells += cell_begin_[c + 1] - cell_begin_[c];
        }
    const bool scan = in_cells <= 2 * slots;
    if (!scan)
      for (int z = -r; z <= r; ++z)
        for (int y = -r; y <= r; ++y)
          for (int x = -r; x <= r; ++x)
            slot[(static_cast<std::size_t>(z + r) * side + (y + r)) * side + (x + r)] = find(centre + Index3(x, y, z));
    for (int cz = clo.z(); scan && cz <= chi.z(); ++cz)
      for (int cy = clo.y(); cy <= chi.y(); ++cy)
        for (int cx = clo.x(); cx <= chi.x(); ++cx) {
          const std::size_t c = cell_linear(Index3(cx, cy, cz));
          for (std::uint32_t w = cell_begin_[c]; w < cell_begin_[c + 1]; ++w) {
            const std::uint32_t local = unit_key_[w] & ((1u << (3 * kShift)) - 1);
            const int vx = (cx << kShift) | static_cast<int>(local & kMask);
            const int vy = (cy << kShift) | static_cast<int>((local >> kShift) & kMask);
            const int vz = (cz << kShift) | static_cast<int>(local >> (2 * kShift));
            if (vx < lo.x() || vx > hi.x() || vy < lo.y() || vy > hi.y() || vz < lo.z() || vz > hi.z()) continue;
            const int ox = vx - centre.x() + r, oy = vy - centre.y() + r, oz = vz - centre.z() + r;
            slot[(static_cast<std::size_t>(oz) * side + oy) * side + ox] = w;
          }
        }
    // The units' moments, voxel by voxel in z, y, x order: sums, so the cost of a normal is set by
    // its units, not by their points.
    Vec3 sum = Vec3::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    double n = 0.0;
    for (int z = -r; z <= r; ++z)
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
          const long w = slot[(static_cast<std::size_t>(z + r) * side + (y + r)) * side + (x + r)];
          if (w < 0) continue;
          const Moments& m = moments_[w];
          sum += Vec3(m.sum[0], m.sum[1], m.sum[2]);
          outer(0, 0) += m.outer[0];
          outer(0, 1) += m.outer[1];
          outer(0, 2) += m.outer[2];
          outer(1, 1) += m.outer[3];
          outer(1, 2) += m.outer[4];
          outer(2, 2) += m.outer[5];
          n += weight(w);
        }
    outer(1, 0) = outer(0, 1);
    outer(2, 0) = outer(0, 2);
    outer(2, 1) = outer(1, 2);
    if (n >= 6 || r > reach) {
      if (n < 3) return Vec3::UnitZ();
      const Vec3 mean = sum / n;
      const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      return eig.eigenvectors().col(0).normalized();  // eigenvalues ascending
    }
  }
}

}  // namespace fcplan
