// Home, the takeoff climb and the return, and georeferenced waypoints: what the path mode and the
// follow mode share (mission.hpp says what they mean).
#pragma once

#include "fcplan/io/mission/mission.hpp"

namespace fcplan::io::detail {

// A mission of `mode` from `start` to `end` (plan frame) without waypoints yet: home (--home, the
// ground below the start, or the start), the takeoff (to the start right above home, else
// takeoff_height_m), whether it starts and ends at home, the gimbal range. Throws InputError for
// bad options.
Mission start_mission(FlightMode mode, const Vec3& start, const Vec3& end, const Georeference& georef,
                      const MissionOptions& options);

// Waypoints in the mission's terms: geodetic position, height above home, true heading, the gimbal
// pitch planned and the one commanded (clamped to the gimbal's range).
class WaypointMaker {
 public:
  WaypointMaker(const Mission& mission, const Georeference& georef) : m_(mission), georef_(georef) {}
  MissionWaypoint operator()(WaypointRole role, const Pose& pose) const;
  // The hover at takeoff height above home, facing `facing`'s yaw, before the landing.
  MissionWaypoint hover_above_home(const Pose& facing, int path_row) const;

 private:
  const Mission& m_;
  const Georeference& georef_;
};

}  // namespace fcplan::io::detail
