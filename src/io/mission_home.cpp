#include "mission_home.hpp"

#include <algorithm>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan::io::detail {

Mission start_mission(FlightMode mode, const Vec3& start, const Vec3& end, const Georeference& georef,
                      const MissionOptions& o) {
  if (!(o.takeoff_height_m >= 0.0)) throw InputError("--takeoff-height must be >= 0 m");
  if (!(o.gimbal_pitch_min_deg < o.gimbal_pitch_max_deg))
    throw InputError("--gimbal-pitch-range MIN,MAX needs MIN < MAX");
  Mission m;
  m.mode = mode;
  m.speed_mps = o.speed_mps;
  m.gimbal_pitch_min_deg = o.gimbal_pitch_min_deg;
  m.gimbal_pitch_max_deg = o.gimbal_pitch_max_deg;
  m.georeference = georef.describe();
  m.start_m = start;
  // Home is where the aircraft is armed: a start that floats above a known ground (a derived start
  // is 1.5 m above the cloud's lowest point) is reached by the takeoff, not armed at.
  if (o.home_m) {
    m.home_m = *o.home_m;
    m.home_from = "--home";
  } else if (o.has_ground && start.z() >= o.ground_z_m) {
    m.home_m = Vec3(start.x(), start.y(), o.ground_z_m);
    m.home_from = "the ground below the start";
  } else {
    m.home_m = start;
    m.home_from = "the start";
  }
  m.home = georef.to_geodetic(m.home_m);
  const double tol = o.home_tolerance_m;
  const Vec3 rise = start - m.home_m;
  m.takeoff_to_start = rise.head<2>().norm() <= tol && rise.z() > tol;
  m.starts_at_home = m.takeoff_to_start || rise.norm() <= tol;
  if (m.takeoff_to_start) {
    m.takeoff_top = georef.to_geodetic(start);
    m.takeoff_top_m = start;
    m.takeoff_height_m = m.takeoff_top.height_m - m.home.height_m;
  } else {
    m.takeoff_height_m = o.takeoff_height_m;
    m.takeoff_top = m.home;
    m.takeoff_top.height_m += o.takeoff_height_m;
    m.takeoff_top_m = georef.to_local(m.takeoff_top);
  }
  // The flight returns home when it ends at home, or at the start right above it.
  m.end_distance_to_home_m = (end - m.home_m).norm();
  if (m.takeoff_to_start) m.end_distance_to_home_m = std::min(m.end_distance_to_home_m, (end - start).norm());
  m.ends_at_home = m.end_distance_to_home_m <= tol;
  return m;
}

MissionWaypoint WaypointMaker::operator()(WaypointRole role, const Pose& pose) const {
  MissionWaypoint w;
  w.role = role;
  w.local_m = pose.position;
  w.geo = georef_.to_geodetic(pose.position);
  // Relative altitude as the controller measures it: the ellipsoidal height difference to home
  // (not local z, which departs from it by the Earth's curvature, ~2 cm at 500 m).
  w.height_m = w.geo.height_m - m_.home.height_m;
  w.heading_deg = georef_.heading_deg(pose.position, pose.yaw_rad);
  w.yaw_rad = pose.yaw_rad;
  w.gimbal_pitch_deg = rad2deg(pose.pitch_rad);
  w.gimbal_command_deg = std::clamp(w.gimbal_pitch_deg, m_.gimbal_pitch_min_deg, m_.gimbal_pitch_max_deg);
  return w;
}

MissionWaypoint WaypointMaker::hover_above_home(const Pose& facing, int path_row) const {
  // Hover above home facing the planned final heading, then land (the takeoff climb reversed).
  MissionWaypoint w = (*this)(WaypointRole::home_hover, Pose{m_.home_m, facing.pitch_rad, facing.yaw_rad});
  w.geo.height_m = m_.home.height_m + m_.takeoff_height_m;
  w.height_m = m_.takeoff_height_m;
  w.local_m = georef_.to_local(w.geo);
  w.path_row = path_row;
  return w;
}

}  // namespace fcplan::io::detail
