// From a plan folder to a flyable mission: the flight in flight-controller terms (geodetic
// positions, heights above the takeoff point, true headings, gimbal pitch), shared by every
// mission format (QGroundControl plan, DJI WPML, KML), and the limit checks reported to the user.
//
// Two ways to fly a plan (docs/flight-export.md):
//  - follow the trajectory (the default): the waypoints of mission::follow_trajectory, flown
//    through without stopping at the trajectory's speeds, a photo at each row of photos.csv (or
//    where the trajectory passes each viewpoint);
//  - follow the path (stop and go): path.csv's viewpoints and pass-through points, hovering at
//    each viewpoint for its photo.
// Home is where the aircraft is armed: the ground below the start when the plan knows a ground,
// else the start, or the user's --home. The takeoff climbs vertically from home: to the start when
// it lies above home, else to `takeoff_height_m`. When the flight returns to the start (the
// planner's collision-free return, planning.return_home), it lands at home; a flight that ends
// elsewhere is never closed with an invented straight return (`ends_at_home` false, warned loudly).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/airspace.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/io/mission/georeference.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/mission/follow.hpp"
#include "fcplan/trajectory/trajectory.hpp"

namespace fcplan::io {

// What a plan folder written by `fcplan plan` holds for export.
struct PlanFolder {
  std::vector<ViewpointRow> viewpoints;  // viewpoints.csv
  std::vector<Waypoint> path;            // path.csv; row 0 is the start position
  std::optional<Trajectory> trajectory;  // trajectory_pieces.json, moved into the plan files' frame
                                         // (by cloud.offset_m) and with its gimbal pitch range
  std::optional<std::vector<PhotoRow>> photos;  // photos.csv, the photo schedule
  bool has_report = false;               // report.json was found
  // report.json: the parameters used (each when present)
  std::optional<double> v_max_mps, a_max_mps2, j_max_mps3, yaw_rate_max_radps, pitch_rate_max_radps;
  std::optional<double> camera_pitch_min_deg, camera_pitch_max_deg;
  std::optional<double> drone_radius_m, map_resolution_m, safe_margin_m;
  std::optional<bool> has_ground;
  std::optional<double> ground_z_m;
  std::optional<double> execution_time_s;  // metrics.execution_time_s: the trajectory's duration
  std::optional<Vec3> cloud_offset_m;    // report.json: cloud.offset_m (local + offset = input frame)
  std::string input_cloud;               // report.json: input.cloud (the file), else input.path
  std::vector<std::string> violations;   // report.json: the limits the plan's trajectory breaks (a
                                         // rejected plan, from <out>-rejected/)
  Airspace airspace;                     // report.json: parameters.airspace (the frame of path.csv)
};

// Reads DIR/viewpoints.csv, DIR/path.csv and, if present, DIR/report.json, trajectory_pieces.json
// and photos.csv. Throws InputError naming the file when one is missing or malformed.
PlanFolder read_plan_folder(const std::filesystem::path& dir);
// A flight's trajectory_pieces.json and photos.csv from `dir` into `plan` (each reset when absent).
void read_flight_files(const std::filesystem::path& dir, PlanFolder& plan);
// One sortie of a plan (issue 22): `plan` with the path, trajectory and photos of `sortie_dir`
// (DIR/sorties/NN).
PlanFolder read_sortie(const PlanFolder& plan, const std::filesystem::path& sortie_dir);

// Whether every path and viewpoint position already looks like UTM (easting 100..900 km, northing
// 0..10000 km): plan files written in the cloud's input frame rather than the recentred local
// frame. `--utm` then adds no offset.
bool plan_in_utm_coordinates(const PlanFolder& plan);

enum class Autopilot { px4, ardupilot };
Autopilot parse_autopilot(const std::string& name);  // "px4" | "ardupilot"; InputError otherwise
std::string to_string(Autopilot a);

enum class FlightMode { trajectory, path };
FlightMode parse_flight_mode(const std::string& name);  // "trajectory" | "path"; InputError otherwise
std::string to_string(FlightMode m);

struct MissionOptions {
  std::optional<Vec3> home_m;       // takeoff and landing point; default: the ground below the start
  double speed_mps = 2.0;           // path mode: cruise speed (limits.v_max_mps)
  double takeoff_height_m = 2.5;    // climb above home when the start is at home (and final hover)
  double photo_hold_s = 1.0;        // path mode: hover at each viewpoint before the photo
  double home_tolerance_m = 0.5;    // a path ends at home (or the start) when its last point is this close
  double gimbal_pitch_min_deg = -85.0;  // the drone's gimbal (default: the plan's camera range)
  double gimbal_pitch_max_deg = 70.0;
  bool has_ground = false;          // the plan's ground (home lies on it below the start)
  double ground_z_m = 0.0;
};

enum class WaypointRole { start, pass_through, photo, home_hover };

struct MissionWaypoint {
  WaypointRole role = WaypointRole::pass_through;
  Vec3 local_m = Vec3::Zero();     // plan frame
  GeoPoint geo;                    // WGS84, ellipsoidal height
  double height_m = 0.0;           // above home (the relative altitude flight controllers use)
  double heading_deg = 0.0;        // vehicle heading, clockwise from true north, [0, 360)
  double yaw_rad = 0.0;            // the planned yaw (follow mode: continuous along the flight)
  double gimbal_pitch_deg = 0.0;   // planned camera pitch (up > 0)
  double gimbal_command_deg = 0.0; // the pitch sent to the gimbal: planned, clamped to its range
  int photo = -1;                  // the photo taken here (index into Mission::photos), or -1
  bool aim = false;                // follow mode: the gimbal (and ArduPilot's heading) turns evenly
                                   // from one aim point to the next: every photo waypoint, and
                                   // between them the fewest waypoints that keep the even turns
                                   // within kAimToleranceDeg of the run photos' pitch and heading
  bool pitch_aim = false;          // the same for the gimbal alone (PX4, whose heading is each
                                   // waypoint's own): the run photos' pitch within kAimToleranceDeg
  int run_count = 0;               // follow mode: photos the camera takes after it by itself (the
  double run_interval_s = 0.0;     // photos photo + 1 .., one every run_interval_s; mission::PhotoRun)
  int viewpoint = -1;              // row of viewpoints.csv of that photo, -1 when none
  int path_row = -1;               // path mode: row of path.csv (-1 for the hover above home)
  double t_s = 0.0;                // follow mode: when the trajectory passes here
  double speed_mps = 0.0;          // cruise speed of the leg from here to the next waypoint
  double corner_radius_m = 0.0;    // follow mode: acceptance radius / turn damping distance
  double ball_radius_m = 0.0;      // follow mode: the same before the legs' share (FollowWaypoint)
};

// The flight's own figures in follow mode (mission::FollowPath).
struct FollowFigures {
  double tolerance_m = 0.0;
  double max_deviation_m = 0.0;
  double min_leg_clearance_m = 0.0;
  int samples = 0, forced_legs = 0;
  bool clearance_checked = false;  // legs were checked against the cloud (and the map)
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
  FlightMode mode = FlightMode::path;
  Vec3 home_m = Vec3::Zero();
  GeoPoint home;
  std::string home_from;                   // "--home", "the ground below the start", "the start"
  Vec3 start_m = Vec3::Zero();             // where the planned flight starts (path row 0)
  double speed_mps = 2.0;                  // the first leg's speed (path mode: every leg's)
  double takeoff_height_m = 2.5;           // the vertical climb from home
  bool takeoff_to_start = false;           // the climb ends at the start, right above home
  double photo_hold_s = 1.0;
  double gimbal_pitch_min_deg = -85.0, gimbal_pitch_max_deg = 70.0;
  std::vector<MissionWaypoint> waypoints;  // after the takeoff climb, in flight order
  std::vector<mission::Photo> photos;      // the photos in flight order (plan frame)
  std::string photos_from;                 // "photos.csv" or "viewpoints"
  bool starts_at_home = true;              // the start is home, or right above it
  bool ends_at_home = false;               // the flight returns home (or above it): it lands there
  double end_distance_to_home_m = 0.0;     // from the last planned point to home (or the start above it)
  std::vector<int> viewpoints_not_on_path; // viewpoints.csv rows never photographed
  std::string georeference;                // Georeference::describe()
  FollowFigures follow;
  std::optional<double> trajectory_time_s; // the trajectory's execution time, for comparison
  // Where the takeoff climb ends: the start right above home, or home + takeoff_height_m.
  GeoPoint takeoff_top;
  Vec3 takeoff_top_m = Vec3::Zero();
  std::vector<MissionArea> areas;          // the plan's airspace: the fence first, then the keep-outs
  std::optional<double> ceiling_height_m;  // airspace.ceiling_m, above home
};

// The stop-and-go mission of path.csv. Throws InputError when the path is empty or names a
// viewpoint row that viewpoints.csv does not have, or for bad options.
Mission build_mission(const PlanFolder& plan, const Georeference& georef, const MissionOptions& options);

// The photos to take along the trajectory: every row of photos.csv when the plan has one and
// `viewpoints_only` is false, else one at each viewpoint of the path, where the trajectory passes
// it (mission::viewpoint_pass_times). `source` is set to "photos.csv" or "viewpoints". Needs
// plan.trajectory.
std::vector<mission::Photo> follow_photos(const PlanFolder& plan, std::string& source, bool viewpoints_only = false);

// The mission that flies `path` (mission::follow_trajectory of the plan's trajectory through
// `photos`, or through the anchors of `triggers` when given: the path's photo indices are then
// anchors', and each anchor's waypoint starts its run). Throws InputError for bad options or a
// path that does not start at the plan's start.
Mission build_follow_mission(const PlanFolder& plan, const mission::FollowPath& path,
                             const std::vector<mission::Photo>& photos, const std::string& photos_from,
                             const Georeference& georef, const MissionOptions& options,
                             const mission::PhotoTriggers* triggers = nullptr);

// A planned pitch this close beyond the gimbal's range is at its bound (the planner's own pitch
// saturates there, to rounding), not clamped.
inline constexpr double kGimbalSlackDeg = 0.01;
// How far the camera's even turns between aim points may stray from a run photo's pitch and
// heading (MissionWaypoint::aim): at 8 m a degree moves the image centre by 14 cm.
inline constexpr double kAimToleranceDeg = 1.0;

// The viewpoints whose photo pitch lies outside [min, max] degrees (by more than kGimbalSlackDeg) (photos of the mission), by
// viewpoints.csv row (or photo index for photos between viewpoints), for refusing a gimbal that
// cannot take them.
std::vector<std::string> photos_beyond_gimbal(const Mission& mission, double min_deg, double max_deg);

}  // namespace fcplan::io
