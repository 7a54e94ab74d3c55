// New viewpoints for uncovered surface units (paper V-C, "sample new viewpoints to cover them").
#pragma once

#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {

// Two unit vectors perpendicular to the unit vector d and to each other (the tilts of a pose).
void perpendiculars(const Vec3& d, Vec3& e1, Vec3& e2);

struct UnitAttempt {
  bool found = false;
  bool closer = false;  // found by a closer look: its pose sees only what faces it (faces_eye)
  Pose pose;
  UnseenReason reason = UnseenReason::kNone;  // when not found
};

// The first safe pose that sees unit u: along its sampling ray (`ray_direction`, zero when it has
// none), then along its normal on either side, at distance D, 0.7 D and 0.45 D, straight and tilted
// by 30 degrees. With `closer_looks`, when none of those does, closer looks (issue 23): on the
// unit's outer side only (its normal turned to the sampling ray; both sides without one), straight
// and in rings 30, 45 and 60 degrees off that normal, from D down to the clearance: each tilt as
// near as the clearance allows from a flat surface (the pose's distance from the tangent plane is
// the range times the cosine of the tilt). A pose they find is to be credited only with the units
// that face it (faces_eye). When none does, why: no safe pose at all (kInternal), only poses whose
// pitch had to be clamped (kGimbal), or occluded from every safe pose tried (kOccluded).
UnitAttempt sample_for_unit(const SurfaceUnits& units, const std::vector<Vec3>& points, std::uint32_t u,
                            const Vec3& ray_direction, const VisibilityModel& visibility, const SafetyModel& safety,
                            double distance_m, bool closer_looks);

// The outer side of unit u: its normal turned to its sampling ray, or zero without one (a unit no
// oriented skeleton point owns: which side is outside is not known).
Vec3 outward_normal(const SurfaceUnits& units, std::uint32_t u, const Vec3& ray_direction);

// The facing test of the closer looks: whether `eye` lies on the outer side of the plane of unit u
// (`outward` its outward_normal; true when that is zero). The coverage metric has none: from behind
// a surface, a line of sight can pass through a wall whose points lie farther apart than the
// occlusion grid's voxels (a 0.25 m sampling on the 0.2 m grid leaves voxels of a wall empty), and
// "see" the far side of the structure. The usual poses keep to D and 30 degrees of a normal, where
// that is rare; poses near a surface and oblique to it would pick such points up wholesale.
bool faces_eye(const Vec3& outward, const Vec3& rep_point, const Vec3& eye);

}  // namespace fcplan
