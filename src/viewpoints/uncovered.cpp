// V-C, last step: new viewpoints for the surface units that no active viewpoint sees. For each
// seed unit the sampling-ray pose of eq. 3 is tried first; when it is unsafe or does not see the
// unit, poses along the surface normal (either side), closer to the surface and tilted follow.
#include "fcplan/viewpoints/uncovered.hpp"

#include <cmath>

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
  const double tilt = deg2rad(30.0);
  UnitAttempt attempt;
  bool any_safe = false, any_unclamped = false, forbidden_sees = false;
  for (double share : kRepairDistanceShares) {
    for (const Vec3& base : bases) {
      Vec3 e1, e2;
      perpendiculars(base, e1, e2);
      const Vec3 dirs[] = {base,
                           std::cos(tilt) * base + std::sin(tilt) * e1,
                           std::cos(tilt) * base - std::sin(tilt) * e1,
                           std::cos(tilt) * base + std::sin(tilt) * e2,
                           std::cos(tilt) * base - std::sin(tilt) * e2};
      for (const Vec3& d : dirs) {
        bool clamped = false;
        const Pose pose = pose_looking_back(target, d, share * distance_m, visibility.camera(), &clamped);
        const SafetyModel::Verdict verdict = safety.check(pose.position);
        if (verdict == SafetyModel::Verdict::kAirspace && !forbidden_sees) forbidden_sees = visibility.sees_unit(pose, u);
        if (verdict != SafetyModel::Verdict::kSafe) continue;
        any_safe = true;
        any_unclamped = any_unclamped || !clamped;
        if (visibility.sees_unit(pose, u)) {
          attempt.found = true;
          attempt.pose = pose;
          return attempt;
        }
      }
    }
  }
  attempt.reason = forbidden_sees ? UnseenReason::kAirspace
                   : !any_safe    ? UnseenReason::kInternal
                   : (!any_unclamped ? UnseenReason::kGimbal : UnseenReason::kOccluded);
  return attempt;
}

}  // namespace fcplan
