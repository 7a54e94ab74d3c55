// What a flight controller or the rules will refuse, found before the field, and how long the
// mission takes (mission::estimate_flight, the vehicle model of docs/flight-export.md). Nothing is
// replanned; each finding names the waypoint or viewpoint and says what to do.
#pragma once

#include <string>
#include <vector>

#include "fcplan/io/mission/mission.hpp"
#include "fcplan/mission/vehicle_model.hpp"

namespace fcplan::io {

struct MissionLimits {
  int max_items = 0;                  // 0 = the format's default (see default_max_items)
  double max_height_m = 120.0;        // regulatory ceiling above the takeoff point (EU open category, FAA part 107)
  double acceptance_radius_m = 2.0;   // path mode: waypoint radius of the controller; follow mode: the largest
  double max_leg_m = 1000.0;          // a longer leg is suspicious (wrong frame or origin?)
  Autopilot autopilot = Autopilot::px4;  // QGC plans: whose semantics the estimate follows
  mission::VehicleLimits vehicle;      // the flight-time estimate's limits (the plan's `limits`)
};

// The largest mission a controller accepts by default, in items:
//  - PX4: 500 on NuttX flight controllers (NUM_MISSIONS_SUPPORTED, PX4-Autopilot PR #18827, 2021;
//    boards may configure another value);
//  - ArduPilot: about 700 on Pixhawk-class boards (ArduPilot issue #1132: "AC3.3 supports something
//    like 700+ waypoints"; Mission Planner issue #1644 quotes 724);
//  - DJI WPML: 65536 waypoints (wpml:index is documented in [0, 65535]).
int default_max_items(const std::string& format, Autopilot autopilot);

struct MissionIssue {
  std::string code;     // "item_count", "split", "below_home", "above_ceiling", "short_leg", "long_leg",
                        // "gimbal_range", "no_return", "start_not_home", "viewpoint_missing", "leg_clearance",
                        // "airspace_not_in_file" (a limit the format cannot carry)
  std::string message;  // one line that names the waypoint/viewpoint and says what to do
  int path_row = -1;
  int viewpoint = -1;
};

struct MissionCheck {
  std::string format;
  int items = 0;        // items in the written file(s) (mission items, or waypoints for WPML/KML)
  std::vector<int> part_items;  // per file when the mission is split to fit the controller
  int max_items = 0;
  int waypoints = 0;
  int photos = 0;
  double length_m = 0.0;
  double min_height_m = 0.0, max_height_m = 0.0;
  mission::FlightEstimate estimate;  // as this format flies it (KML: as the QGC plan would)
  std::vector<std::string> controller_settings;  // parameters the mission relies on, "NAME = value"
  std::vector<MissionIssue> warnings;
};

// Checks the mission against the limits and estimates its flight time; `items` is the count of the
// format about to be written (`part_items` its parts when split).
MissionCheck check_mission(const Mission& mission, const MissionLimits& limits, const std::string& format,
                           int items, int max_items, const std::vector<int>& part_items = {});

// The flight time of the mission as `format` flies it (stops, holds, corner radii; see
// docs/flight-export.md). `acceptance_radius_m` is the path mode's controller radius.
mission::FlightEstimate estimate_mission(const Mission& mission, const std::string& format, Autopilot autopilot,
                                         const mission::VehicleLimits& limits, double acceptance_radius_m);

// Follow mode: each speed change is a mission item, and a slower speed on legs too short (between
// their corners) for the vehicle to reach the speed in force changes nothing: such changes are
// dropped (the legs keep the speed in force), as long as the estimates of the mission as PX4 (and
// DJI) and as ArduPilot fly it stay the same (to 1 ms). Returns how many were dropped.
int drop_idle_speed_changes(Mission& mission, const mission::VehicleLimits& limits);

// The acceptance radius ArduPilot flies a follow-mode mission with (WPNAV_RADIUS, one value;
// Copter ignores the per-waypoint radius), and the waypoints that must stop instead of cutting
// their corner by it (mission::choose_shared_radius over the waypoints' clear balls); they hold
// kArduPilotStopHoldS, Copter's smallest hold (whole seconds).
inline constexpr double kArduPilotStopHoldS = 1.0;
mission::SharedRadius ardupilot_radius(const Mission& mission, const mission::VehicleLimits& limits);

// The check as JSON text (the summary written beside the mission file).
std::string check_to_json(const std::vector<MissionCheck>& checks, const Mission& mission);

}  // namespace fcplan::io
