// V-C, last step: new viewpoints for the surface units that no active viewpoint sees. For each
// seed unit the sampling-ray pose of eq. 3 is tried first; when it is unsafe or does not see the
// unit, poses along the surface normal (either side), closer to the surface and tilted follow.
// Then, only for the units all of those fail, the closer looks of issue 23: under a low roof,
// between close parts, on a face that only an oblique pose sees.
#include "fcplan/viewpoints/uncovered.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <utility>
#include <vector>

#include "fcplan/core/angles.hpp"

namespace fcplan {

void perpendiculars(const Vec3& d, Vec3& e1, Vec3& e2) {
  const Vec3 helper = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  e1 = d.cross(helper).normalized();
  e2 = d.cross(e1).normalized();
}

Vec3 outward_normal(const SurfaceUnits& units, std::uint32_t u, const Vec3& ray_direction) {
  if (ray_direction.isZero()) return Vec3::Zero();
  const Vec3 n = units.normal(u);
  return n.dot(ray_direction) < 0.0 ? Vec3(-n) : n;
}

bool faces_eye(const Vec3& outward, const Vec3& rep_point, const Vec3& eye) {
  return outward.isZero() || outward.dot(eye - rep_point) > 0.0;
}

namespace {

// Closer looks: the tilts off the normal (the straight and 30-degree poses at 1, 0.7 and 0.45 D
// are the usual repair's), and the directions around it at each tilt.
constexpr double kCloserTiltsDeg[] = {0.0, 30.0, 45.0, 60.0};
constexpr int kRingDirections = 8;
// A pose this much beyond the clearance from the tangent plane: a curved or rough surface has
// points nearer than the plane.
constexpr double kClearanceSlack = 1.05;

}  // namespace

UnitAttempt sample_for_unit(const SurfaceUnits& units, const std::vector<Vec3>& points, std::uint32_t u,
                            const Vec3& ray_direction, const VisibilityModel& visibility, const SafetyModel& safety,
                            double distance_m, bool closer_looks) {
  const Vec3& target = points[units.rep(u)];
  Vec3 normal = units.normal(u);
  if (!ray_direction.isZero() && normal.dot(ray_direction) < 0.0) normal = -normal;
  std::vector<Vec3> bases;
  if (!ray_direction.isZero()) bases.push_back(ray_direction);
  bases.push_back(normal);
  bases.push_back(-normal);
  UnitAttempt attempt;
  bool any_safe = false, any_unclamped = false, forbidden_sees = false;
  // Whether the pose at `range` along `d` is safe and sees u; it becomes the attempt's pose if so.
  const auto try_pose = [&](const Vec3& d, double range) {
    bool clamped = false;
    const Pose pose = pose_looking_back(target, d, range, visibility.camera(), &clamped);
    const SafetyModel::Verdict verdict = safety.check(pose.position);
    if (verdict == SafetyModel::Verdict::kAirspace && !forbidden_sees) forbidden_sees = visibility.sees_unit(pose, u);
    if (verdict != SafetyModel::Verdict::kSafe) return false;
    any_safe = true;
    any_unclamped = any_unclamped || !clamped;
    if (!visibility.sees_unit(pose, u)) return false;
    attempt.found = true;
    attempt.pose = pose;
    return true;
  };
  const double tilt = deg2rad(30.0);
  for (double share : kRepairDistanceShares)
    for (const Vec3& base : bases) {
      Vec3 e1, e2;
      perpendiculars(base, e1, e2);
      const Vec3 dirs[] = {base, std::cos(tilt) * base + std::sin(tilt) * e1, std::cos(tilt) * base - std::sin(tilt) * e1,
                           std::cos(tilt) * base + std::sin(tilt) * e2, std::cos(tilt) * base - std::sin(tilt) * e2};
      for (const Vec3& d : dirs)
        if (try_pose(d, share * distance_m)) return attempt;
    }
  if (closer_looks) {
    // (range, tilt) pairs the usual poses leave out, farthest first (a far pose sees the most
    // around u), the least tilt first at a range: the usual shares of D at 45 and 60 degrees; at
    // every tilt, nearer than 0.45 D down to the nearest the clearance allows.
    const double nearest = kRepairDistanceShares[std::size(kRepairDistanceShares) - 1] * distance_m;
    std::vector<std::pair<double, double>> looks;
    for (double tilt_deg : kCloserTiltsDeg) {
      const double closest = kClearanceSlack * safety.clearance_m() / std::cos(deg2rad(tilt_deg));
      if (tilt_deg > 30.0)
        for (double share : kRepairDistanceShares)
          if (share * distance_m >= closest) looks.emplace_back(share * distance_m, tilt_deg);
      if (closest < nearest) {
        looks.emplace_back(0.5 * (nearest + closest), tilt_deg);
        looks.emplace_back(closest, tilt_deg);
      }
    }
    std::stable_sort(looks.begin(), looks.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    // The outer side only, where the sampling ray tells it.
    std::vector<Vec3> sides{normal};
    if (ray_direction.isZero()) sides.push_back(-normal);
    for (const auto& [range, tilt_deg] : looks)
      for (const Vec3& side : sides) {
        Vec3 e1, e2;
        perpendiculars(side, e1, e2);
        const double c = std::cos(deg2rad(tilt_deg)), s = std::sin(deg2rad(tilt_deg));
        const int count = tilt_deg == 0.0 ? 1 : kRingDirections;
        for (int k = 0; k < count; ++k) {
          const double a = 2.0 * std::numbers::pi * k / count;
          if (try_pose(c * side + s * (std::cos(a) * e1 + std::sin(a) * e2), range)) {
            attempt.closer = true;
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
