// V-C, last step: new viewpoints for the surface units that no active viewpoint sees. For each
// seed unit the sampling-ray pose of eq. 3 is tried first; when it is unsafe or does not see the
// unit, poses along the surface normal (either side), closer to the surface and tilted follow.
// Only when all of those fail, closer looks (issue 23): down to the clearance limit, and up to 60
// degrees off the normal, for surface that only a near or oblique pose sees (under a low roof,
// between close parts).
#include "fcplan/viewpoints/uncovered.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "fcplan/core/angles.hpp"

namespace fcplan {

void perpendiculars(const Vec3& d, Vec3& e1, Vec3& e2) {
  const Vec3 helper = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  e1 = d.cross(helper).normalized();
  e2 = d.cross(e1).normalized();
}

UnitAttempt sample_for_unit(const SurfaceUnits& units, const std::vector<Vec3>& points, std::uint32_t u,
                            const Vec3& ray_direction, const VisibilityModel& visibility, const SafetyModel& safety,
                            double distance_m) {
  const Vec3& target = points[units.rep(u)];
  Vec3 normal = units.normal(u);
  if (!ray_direction.isZero() && normal.dot(ray_direction) < 0.0) normal = -normal;
  std::vector<Vec3> bases;
  if (!ray_direction.isZero()) bases.push_back(ray_direction);
  bases.push_back(normal);
  bases.push_back(-normal);
  UnitAttempt attempt;
  bool any_safe = false, any_unclamped = false, forbidden_sees = false;
  // The first of `dirs` whose pose at `range` is safe and sees u becomes the attempt's pose.
  const auto try_poses = [&](double range, const std::vector<Vec3>& dirs) {
    for (const Vec3& d : dirs) {
      bool clamped = false;
      const Pose pose = pose_looking_back(target, d, range, visibility.camera(), &clamped);
      const SafetyModel::Verdict verdict = safety.check(pose.position);
      if (verdict == SafetyModel::Verdict::kAirspace && !forbidden_sees) forbidden_sees = visibility.sees_unit(pose, u);
      if (verdict != SafetyModel::Verdict::kSafe) continue;
      any_safe = true;
      any_unclamped = any_unclamped || !clamped;
      if (visibility.sees_unit(pose, u)) {
        attempt.found = true;
        attempt.pose = pose;
        return true;
      }
    }
    return false;
  };
  // `count` directions `tilt_deg` off `base`, evenly around it.
  const auto ring = [](const Vec3& base, double tilt_deg, int count) {
    Vec3 e1, e2;
    perpendiculars(base, e1, e2);
    const double tilt = deg2rad(tilt_deg);
    std::vector<Vec3> out;
    for (int k = 0; k < count; ++k) {
      const double a = 2.0 * std::numbers::pi * k / count;
      out.push_back(std::cos(tilt) * base + std::sin(tilt) * (std::cos(a) * e1 + std::sin(a) * e2));
    }
    return out;
  };
  for (double share : kRepairDistanceShares)
    for (const Vec3& base : bases) {
      Vec3 e1, e2;
      perpendiculars(base, e1, e2);
      const double tilt = deg2rad(30.0);
      if (try_poses(share * distance_m,
                    {base, std::cos(tilt) * base + std::sin(tilt) * e1, std::cos(tilt) * base - std::sin(tilt) * e1,
                     std::cos(tilt) * base + std::sin(tilt) * e2, std::cos(tilt) * base - std::sin(tilt) * e2}))
        return attempt;
    }
  // Closer looks: nearer than the repair's nearest, down to just beyond the clearance; then 45 and
  // 60 degrees off each base at every distance down to it.
  const double nearest = kRepairDistanceShares[std::size(kRepairDistanceShares) - 1] * distance_m;
  const double limit = 1.05 * safety.clearance_m();
  for (double range : {0.5 * (nearest + limit), limit})
    if (range < nearest)
      for (const Vec3& base : bases) {
        std::vector<Vec3> dirs{base};
        for (const Vec3& d : ring(base, 30.0, 8)) dirs.push_back(d);
        if (try_poses(range, dirs)) return attempt;
      }
  for (double tilt_deg : {45.0, 60.0})
    for (double range : {distance_m, nearest, limit})
      if (range >= limit)
        for (const Vec3& base : bases)
          if (try_poses(range, ring(base, tilt_deg, 8))) return attempt;
  attempt.reason = forbidden_sees ? UnseenReason::kAirspace
                   : !any_safe    ? UnseenReason::kInternal
                   : (!any_unclamped ? UnseenReason::kGimbal : UnseenReason::kOccluded);
  return attempt;
}

}  // namespace fcplan
