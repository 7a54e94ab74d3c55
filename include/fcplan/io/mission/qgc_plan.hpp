// The QGroundControl plan file (`mission.plan`): JSON as QGroundControl saves it.
//
// Format (QGroundControl developer guide, "Plan File Format", docs.qgroundcontrol.com
// qgc-dev-guide/file_formats/plan.html): top level {fileType "Plan", version 1, groundStation,
// mission, geoFence, rallyPoints}; mission {version 2, firmwareType (MAV_AUTOPILOT: 12 PX4,
// 3 ArduPilot), vehicleType (MAV_TYPE: 2 quadrotor), cruiseSpeed, hoverSpeed, plannedHomePosition
// [lat, lon, alt], items}; each SimpleItem {autoContinue, command (MAV_CMD), doJumpId, frame
// (MAV_FRAME), params[7], type "SimpleItem"} maps onto one MAVLink MISSION_ITEM. QGroundControl
// writes NaN params as null.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "fcplan/io/mission/mission.hpp"

namespace fcplan::io {

// MAVLink command and frame numbers used (mavlink.io common.xml).
namespace mav {
constexpr int NAV_WAYPOINT = 16, NAV_RETURN_TO_LAUNCH = 20, NAV_LAND = 21, NAV_TAKEOFF = 22;
constexpr int CONDITION_YAW = 115, DO_CHANGE_SPEED = 178, DO_MOUNT_CONTROL = 205;
constexpr int DO_GIMBAL_MANAGER_PITCHYAW = 1000, IMAGE_START_CAPTURE = 2000;
constexpr int FRAME_MISSION = 2, FRAME_GLOBAL_RELATIVE_ALT = 3;
constexpr int AUTOPILOT_ARDUPILOTMEGA = 3, AUTOPILOT_PX4 = 12, TYPE_QUADROTOR = 2;
}  // namespace mav

struct QgcOptions {
  Autopilot autopilot = Autopilot::px4;
  double acceptance_radius_m = 2.0;  // path mode: NAV_WAYPOINT param2 (follow mode: each waypoint's own)
  double yaw_rate_dps = 57.3;        // ArduPilot CONDITION_YAW turn rate at a stop (limits.yaw_rate_max_radps)
  int max_items = 0;                 // split into missions of at most this many items (0: never)
  std::vector<bool> stop_at;         // follow mode, per waypoint: hold (stop) there instead of flying
                                     // through (ArduPilot's waypoints whose clear ball is smaller than
                                     // WPNAV_RADIUS: io::ardupilot_radius)
  double stop_hold_s = 1.0;
};

// The mission as one or more plans: one when it fits `max_items`, else missions that continue one
// another (each but the last ends hovering at its last waypoint; the next starts by flying on from
// there, with the speed, gimbal and heading state it needs). Items (see the .cpp for why):
//  - path mode, per viewpoint: PX4 gimbal, waypoint (hold, yaw), capture; ArduPilot waypoint
//    (hold), yaw, mount, waypoint again, capture;
//  - follow mode: waypoints flown through (hold 0, each its own acceptance radius and heading), a
//    capture at each photo, and from each photo the gimbal (and on ArduPilot the heading) turning
//    towards the next photo's at the rate that gets it there on time, a speed change where the
//    trajectory's speed changes.
std::vector<nlohmann::json> qgc_plans(const Mission& mission, const QgcOptions& options);

// Writes a plan as indented JSON (QGroundControl indents with four spaces).
void write_qgc_plan(const std::filesystem::path& path, const nlohmann::json& plan);

}  // namespace fcplan::io
