#include "fcplan/mission/leg_clearance.hpp"

#include <algorithm>
#include <cmath>

namespace fcplan::mission {

LegClearance::LegClearance(const KdTree* cloud, const SafeSpace* map, double drone_radius_m, double floor_z)
    : cloud_(cloud), map_(map), radius_(drone_radius_m), floor_z_(floor_z) {}

double LegClearance::point_clearance(const Vec3& p) const {
  if (!has_cloud()) return std::numeric_limits<double>::infinity();
  return std::sqrt(cloud_->nearest(p).distance_sq);
}

double LegClearance::segment_clearance(const Vec3& a, const Vec3& b, double resolution_m) const {
  if (!has_cloud()) return std::numeric_limits<double>::infinity();
  const double length = (b - a).norm();
  double best = point_clearance(b);
  if (length == 0.0) return best;
  double s = 0.0;
  while (s < length) {
    const double d = point_clearance(a + (b - a) * (s / length));
    best = std::min(best, d);
    // Nothing within (d - best) further on can come closer than `best`; once the distance is near
    // the best found, step by the resolution.
    s += std::max(d - best, resolution_m);
  }
  return best;
}

bool LegClearance::leg_clear(const Vec3& a, const Vec3& b, double floor_z) const {
  if (std::min(a.z(), b.z()) < floor_z) return false;  // a straight leg is lowest at an end
  if (map_ && !map_->segment_free(a, b)) return false;
  if (!has_cloud()) return true;
  // Only whether the distance falls below the radius matters: skip by the margin above it.
  constexpr double kStep = 0.005;
  const double length = (b - a).norm();
  for (double s = 0.0;;) {
    const double d = point_clearance(length > 0.0 ? a + (b - a) * (std::min(s, length) / length) : a);
    if (d < radius_) return false;
    if (s >= length) return true;
    s = std::min(length, s + std::max(d - radius_, kStep));
  }
}

}  // namespace fcplan::mission
