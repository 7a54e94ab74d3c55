// New viewpoints for uncovered surface units (paper V-C, "sample new viewpoints to cover them").
#pragma once

#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {

// Two unit vectors perpendicular to the unit vector d and to each other (the tilts of a pose).
void perpendiculars(const Vec3& d, Vec3& e1, Vec3& e2);

struct UnitAttempt {
  bool found = false;
  Pose pose;
  UnseenReason reason = UnseenReason::kNone;  // when not found
};

// The first safe pose that sees unit u: along its sampling ray (`ray_direction`, zero when it has
// none), then along its normal on either side, at distance D, 0.7 D and 0.45 D, straight and tilted
// by 30 degrees. When none does, why: no safe pose at all (kInternal), only poses whose pitch had to
// be clamped (kGimbal), or occluded from every safe pose tried (kOccluded).
UnitAttempt sample_for_unit(const SurfaceUnits& units, const std::vector<Vec3>& points, std::uint32_t u,
                            const Vec3& ray_direction, const VisibilityModel& visibility, const SafetyModel& safety,
                            double distance_m);

}  // namespace fcplan
