// Whether a straight mission leg is safe to fly: at least the drone radius from every cloud point
// (the exact distance, from the kd-tree), through free voxels of the planner's map (the planner's
// own leg test, SafeSpace::segment_free), and above the ground's floor. A mission leg replaces a
// stretch of the checked trajectory, so it must pass the checks that stretch passed.
#pragma once

#include <limits>

#include "fcplan/core/types.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/planning/safe_space.hpp"

namespace fcplan::mission {

class LegClearance {
 public:
  // `cloud` and `map` may be null (that test is then skipped); both must outlive this object.
  // `floor_z`: the lowest height a leg may take (the ground plus the drone radius; minus infinity
  // without a ground). Not thread safe only in the sense of its references: queries are const.
  LegClearance(const KdTree* cloud, const SafeSpace* map, double drone_radius_m,
               double floor_z = -std::numeric_limits<double>::infinity());

  double drone_radius_m() const { return radius_; }
  double floor_z() const { return floor_z_; }
  bool has_cloud() const { return cloud_ != nullptr && !cloud_->empty(); }

  // Distance from p to the nearest cloud point (infinite without a cloud).
  double point_clearance(const Vec3& p) const;
  // The smallest distance from the segment a -> b to the cloud, found by stepping along it as far
  // as the distance at the last step allows (the distance is 1-Lipschitz along the segment), so it
  // is exact to `resolution_m` once it comes within that of the radius. Infinite without a cloud.
  double segment_clearance(const Vec3& a, const Vec3& b, double resolution_m = 0.005) const;
  // Whether the leg a -> b passes all three tests; `floor_z` below this object's floor lets a leg
  // go as low as the trajectory it replaces did (the legs of a start below the ground).
  bool leg_clear(const Vec3& a, const Vec3& b, double floor_z) const;
  bool leg_clear(const Vec3& a, const Vec3& b) const { return leg_clear(a, b, floor_z_); }

 private:
  const KdTree* cloud_;
  const SafeSpace* map_;
  double radius_;
  double floor_z_;
};

}  // namespace fcplan::mission
