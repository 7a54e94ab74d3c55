// From a plan folder to a flyable mission: the flight in flight-controller terms (geodetic
// positions, heights above the takeoff point, true headings, gimbal pitch), shared by every
// mission format (QGroundControl plan, DJI WPML, KML), and the limit checks reported to the user.
//
// The flight: take off vertically at home to `takeoff_height_m`, fly the planned path (viewpoints
// and pass-through points in the order of path.csv), and, when the path returns home (the planner's
// collision-free return, planning.return_home), hover `takeoff_height_m` above home and land there.
// A path that does not end at home is never closed with an invented straight return: the mission
// then ends at the last waypoint and `ends_at_home` is false (warned loudly).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/airspace.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/io/mission/georeference.hpp"
#include "fcplan/io/plan_files.hpp"

namespace fcplan::io {

// What a plan folder written by `fcplan plan` holds for export.
struct PlanFolder {
  std::vector<ViewpointRow> viewpoints;  // viewpoints.csv
  std::vector<Waypoint> path;            // path.csv; row 0 is the start position
  bool has_report = false;               // report.json was found
  std::optional<double> v_max_mps;       // report.json: parameters used, limits.v_max_mps
  std::optional<double> yaw_rate_max_radps;  // report.json: limits.yaw_rate_max_radps
  std::optional<Vec3> cloud_offset_m;    // report.json: cloud.offset_m (local + offset = input frame)
  std::vector<std::string> violations;   // report.json: the limits the plan's trajectory breaks (a
                                         // rejected plan, from <out>-rejected/)
  Airspace airspace;                     // report.json: parameters.airspace (the frame of path.csv)
};

// Reads DIR/viewpoints.csv, DIR/path.csv and, if present, DIR/report.json. Throws InputError
// naming the file when one is missing or malformed.
PlanFolder read_plan_folder(const std::filesystem::path& dir);

// Whether every path and viewpoint position already looks like UTM (easting 100..900 km, northing
// 0..10000 km): plan files written in the cloud's input frame rather than the recentred local
// frame. `--utm` then adds no offset.
bool plan_in_utm_coordinates(const PlanFolder& plan);

enum class Autopilot { px4, ardupilot };
Autopilot parse_autopilot(const std::string& name);  // "px4" | "ardupilot"; InputError otherwise
std::string to_string(Autopilot a);

struct MissionOptions {
  std::optional<Vec3> home_m;       // takeoff and landing point; default: path row 0 (the start)
  double speed_mps = 2.0;           // cruise speed (limits.v_max_mps)
  double takeoff_height_m = 2.5;    // vertical climb above home before the first leg (and final hover)
  double photo_hold_s = 1.0;        // hover at each viewpoint before the photo (settles yaw and gimbal)
  double home_tolerance_m = 0.5;    // the path ends at home when its last point is this close
  double gimbal_pitch_min_deg = -90.0;  // the drone's gimbal; typical DJI enterprise gimbals
  double gimbal_pitch_max_deg = 30.0;
};

enum class WaypointRole { start, pass_through, viewpoint, home_hover };

struct MissionWaypoint {
  WaypointRole role = WaypointRole::pass_through;
  Vec3 local_m = Vec3::Zero();     // plan frame
  GeoPoint geo;                    // WGS84, ellipsoidal height
  double height_m = 0.0;           // above home (the relative altitude flight controllers use)
  double heading_deg = 0.0;        // vehicle heading, clockwise from true north, [0, 360)
  double gimbal_pitch_deg = 0.0;   // planned camera pitch (up > 0)
  double gimbal_command_deg = 0.0; // the pitch sent to the gimbal: planned, clamped to its range
  int viewpoint = -1;              // row of viewpoints.csv, -1 when no photo is taken here
  int path_row = -1;               // row of path.csv (-1 for the hover above home)
};

// One limit of the plan's airspace, georeferenced: the fence (inclusion) or a keep-out (exclusion),
// as an open ring of geodetic vertices (the first not repeated at the end) with its heights above
// home (unset: unbounded; a keep-out box's and prism's floor and ceiling, the fence's ceiling_m).
struct MissionArea {
  std::string name;  // "fence", "keep_out_boxes_m[0]", "keep_out_prisms[1]"
  bool inclusion = false;
  std::vector<GeoPoint> ring;
  std::optional<double> floor_height_m, ceiling_height_m;
};

struct Mission {
  Vec3 home_m = Vec3::Zero();
  GeoPoint home;
  double speed_mps = 2.0;
  double takeoff_height_m = 2.5;
  double photo_hold_s = 1.0;
  double gimbal_pitch_min_deg = -90.0, gimbal_pitch_max_deg = 30.0;
  std::vector<MissionWaypoint> waypoints;  // after the takeoff climb, in flight order
  bool starts_at_home = true;              // path row 0 is home
  bool ends_at_home = false;               // the path returns home: the mission lands there
  double end_distance_to_home_m = 0.0;     // from the last path point to home
  std::vector<int> viewpoints_not_on_path; // viewpoints.csv rows never visited: no photo
  std::string georeference;                // Georeference::describe()
  std::vector<MissionArea> areas;          // the plan's airspace: the fence first, then the keep-outs
  std::optional<double> ceiling_height_m;  // airspace.ceiling_m, above home
};

// Builds the mission from the plan. Throws InputError when the path is empty or names a viewpoint
// row that viewpoints.csv does not have; ConfigError-like InputError for bad options.
Mission build_mission(const PlanFolder& plan, const Georeference& georef, const MissionOptions& options);

// ---- checks --------------------------------------------------------------------------------

struct MissionLimits {
  int max_items = 0;                  // 0 = the format's default (see default_max_items)
  double max_height_m = 120.0;        // regulatory ceiling above the takeoff point (EU open category, FAA part 107)
  double acceptance_radius_m = 2.0;   // waypoint radius of the controller
  double max_leg_m = 1000.0;          // a longer leg is suspicious (wrong frame or origin?)
};

// The largest mission a controller accepts by default, in items:
//  - PX4: 500 on NuttX flight controllers (NUM_MISSIONS_SUPPORTED, PX4-Autopilot PR #18827, 2021;
//    boards may configure another value);
//  - ArduPilot: about 700 on Pixhawk-class boards (ArduPilot issue #1132: "AC3.3 supports something
//    like 700+ waypoints"; Mission Planner issue #1644 quotes 724);
//  - DJI WPML: 65536 waypoints (wpml:index is documented in [0, 65535]).
int default_max_items(const std::string& format, Autopilot autopilot);

struct MissionIssue {
  std::string code;     // "item_count", "below_home", "above_ceiling", "short_leg", "long_leg",
                        // "gimbal_range", "no_return", "start_not_home", "viewpoint_missing",
                        // "airspace_not_in_file" (a limit the format cannot carry)
  std::string message;  // one line that names the waypoint/viewpoint and says what to do
  int path_row = -1;
  int viewpoint = -1;
};

struct MissionCheck {
  std::string format;
  int items = 0;        // items in the written file (mission items, or waypoints for WPML/KML)
  int max_items = 0;
  int waypoints = 0;
  int photos = 0;
  double length_m = 0.0;
  double min_height_m = 0.0, max_height_m = 0.0;
  std::vector<MissionIssue> warnings;
};

// Checks the mission against the limits; `items` is the count of the format about to be written.
MissionCheck check_mission(const Mission& mission, const MissionLimits& limits, const std::string& format,
                           int items, int max_items);

// The check as JSON text (the summary written beside the mission file).
std::string check_to_json(const std::vector<MissionCheck>& checks, const Mission& mission);

}  // namespace fcplan::io
