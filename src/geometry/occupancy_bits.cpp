#include "fcplan/geometry/occupancy_bits.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/visibility.hpp"

namespace fcplan {

OccupancyBits::OccupancyBits(const std::vector<Vec3>& points, double resolution_m) : resolution_(resolution_m) {
  if (!(resolution_m > 0.0)) throw PlanningError("occupancy resolution must be > 0");
  const Aabb box = occupancy_box(points, resolution_m);  // the byte grid's box: the same origin
  origin_ = box.min;
  const Vec3 size = box.extent();
  double words = 1.0;
  for (int k = 0; k < 3; ++k) {
    bricks_[k] = (std::max(1, static_cast<int>(std::ceil(size[k] / resolution_m)) + 1) + 3) / 4;
    dims_[k] = 4 * bricks_[k];
    words *= bricks_[k];
  }
  if (words > 2.0e9)
    throw PlanningError("occupancy of " + std::to_string(dims_.x()) + " x " + std::to_string(dims_.y()) + " x " +
                        std::to_string(dims_.z()) + " voxels is too large; check the cloud's units");
  words_.assign(static_cast<std::size_t>(words), 0);
  for (const Vec3& p : points) {
    if (!p.allFinite()) continue;  // occupies nothing (callers reject such clouds; see CoverageModel)
    const Index3 i = index_of(p);
    words_[brick_of(i)] |= std::uint64_t{1} << bit_of(i);
  }
}

std::size_t OccupancyBits::occupied() const {
  std::size_t n = 0;
  for (std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

bool OccupancyBits::line_of_sight(const Vec3& eye, const Vec3& point) const {
  // traverse_segment(point -> eye) with line_of_sight's visitor, term for term.
  const Vec3 ga = (point - origin_) / resolution_, gb = (eye - origin_) / resolution_;
  int cur[3], last[3], step[3];
  double t_max[3], t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double fa = std::floor(ga[k]);
    cur[k] = static_cast<int>(fa);
    last[k] = static_cast<int>(std::floor(gb[k]));
    const double d = gb[k] - ga[k];
    if (d > 0) {
      step[k] = 1;
      t_delta[k] = 1.0 / d;
      t_max[k] = (fa + 1.0 - ga[k]) * t_delta[k];
    } else if (d < 0) {
      step[k] = -1;
      t_delta[k] = -1.0 / d;
      t_max[k] = (ga[k] - fa) * t_delta[k];
    } else {
      step[k] = 0;
      t_delta[k] = kInf;
      t_max[k] = kInf;
    }
  }
  const int target[3] = {cur[0], cur[1], cur[2]};
  const int n = std::abs(last[0] - cur[0]) + std::abs(last[1] - cur[1]) + std::abs(last[2] - cur[2]);
  bool in_block = true;  // the target's 3x3x3 block never occludes; once left, never re-entered
  for (int i = 0; i < n; ++i) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    if (cur[k] == last[k]) {  // never past the last voxel along an axis already reached
      int alt = -1;
      for (int j = 0; j < 3; ++j)
        if (cur[j] != last[j] && (alt < 0 || t_max[j] < t_max[alt])) alt = j;
      if (alt < 0) break;
      k = alt;
    }
    cur[k] += step[k];
    t_max[k] += t_delta[k];
    if (in_block) {
      if (std::abs(cur[0] - target[0]) <= 1 && std::abs(cur[1] - target[1]) <= 1 && std::abs(cur[2] - target[2]) <= 1)
        continue;
      in_block = false;
    }
    if (static_cast<unsigned>(cur[0]) >= static_cast<unsigned>(dims_.x()) ||
        static_cast<unsigned>(cur[1]) >= static_cast<unsigned>(dims_.y()) ||
        static_cast<unsigned>(cur[2]) >= static_cast<unsigned>(dims_.z()))
      continue;  // outside the grid: free
    const std::size_t brick =
        (static_cast<std::size_t>(cur[2] >> 2) * bricks_.y() + static_cast<std::size_t>(cur[1] >> 2)) * bricks_.x() +
        static_cast<std::size_t>(cur[0] >> 2);
    const int bit = (cur[0] & 3) | ((cur[1] & 3) << 2) | ((cur[2] & 3) << 4);
    if ((words_[brick] >> bit) & 1u) return false;
  }
  return true;
}

}  // namespace fcplan
