// How long the follow-mode mission of a trajectory takes (issue 22: a sortie must fit the battery
// as it is flown, not only as its trajectory): the waypoints of follow_trajectory as `fcplan
// export` hands them to a controller, timed by the vehicle model (vehicle_model.hpp), with the
// export's take-off and landing: home is the ground below the start when the scene has a ground
// under it, else the start; the vehicle climbs vertically to the start right above home, or to
// `takeoff_height_m` above home, and ends with the same climb reversed.
#pragma once

#include <optional>
#include <vector>

#include "fcplan/mission/follow.hpp"
#include "fcplan/mission/vehicle_model.hpp"

namespace fcplan::mission {

struct TakeoffModel {
  std::optional<double> ground_z_m;  // a known ground (plan frame): home is on it, below the start
  double takeoff_height_m = 2.5;     // the climb above home when the start is at home (`--takeoff-height`)
  double home_tolerance_m = 0.5;     // a start or an end this close to home is at home
};

// The estimate of flying `path` (its first waypoint the start, its last the end) from home to home.
FlightEstimate estimate_follow_flight(const FollowPath& path, const TakeoffModel& takeoff, const VehicleLimits& limits);

}  // namespace fcplan::mission
