// The QGroundControl plan writer. Sources for the command parameters (MAVLink common message set,
// mavlink.io/en/messages/common.html, and the autopilots' documentation):
//  - MAV_CMD_NAV_TAKEOFF 22: p4 yaw (NaN = unchanged), p5-7 lat, lon, alt.
//  - MAV_CMD_NAV_WAYPOINT 16: p1 hold time s, p2 acceptance radius m, p3 pass radius (0 = through
//    the point), p4 yaw deg clockwise from north (PX4 turns to it; ArduPilot Copter ignores it).
//  - MAV_CMD_DO_CHANGE_SPEED 178: p1 speed type (1 = ground speed), p2 speed m/s, p3 throttle (-1 =
//    no change).
//  - MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW 1000 (PX4): p1 pitch deg (up > 0), p2 yaw deg (relative to
//    the vehicle unless YAW_LOCK), p3/p4 rates (NaN = unset), p5 GIMBAL_MANAGER_FLAGS (PITCH_LOCK 8:
//    pitch relative to the horizon), p7 gimbal device id (0 = all).
//  - MAV_CMD_DO_MOUNT_CONTROL 205 (ArduPilot): p1 pitch deg, p2 roll deg, p3 yaw deg (body frame),
//    p7 MAV_MOUNT_MODE (2 = MAVLINK_TARGETING).
//  - MAV_CMD_CONDITION_YAW 115 (ArduPilot): p1 angle deg from north, p2 rate deg/s, p3 direction
//    (0 = the shorter way), p4 0 = absolute.
//  - MAV_CMD_IMAGE_START_CAPTURE 2000: p1 camera id (0 = all), p2 interval s, p3 total images (1),
//    p4 capture sequence number from 1 (single capture only; stops double captures on resend).
//  - MAV_CMD_NAV_LAND 21: p4 yaw, p5-7 lat, lon, alt.
//
// When the do-commands run: PX4 executes the items between two waypoints once the first waypoint
// is reached (after its hold), so PX4 gets gimbal -> waypoint(hold, yaw) -> capture. ArduPilot's
// AP_Mission starts the do-commands that follow a navigation command as soon as that command
// starts (while flying to it), and CONDITION_YAW gates only the do-commands after it (ArduPilot
// issue #33238). So ArduPilot gets waypoint(hold) -> yaw -> mount, which turn during the approach
// and the hold, then the same waypoint again, reached at once, -> capture, fired at the viewpoint.
#include "fcplan/io/mission/qgc_plan.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "fcplan/io/output_dir.hpp"

namespace fcplan::io {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ItemList {
  json items = json::array();
  int photos = 0;

  void add(int command, int frame, std::array<double, 7> p) {
    json item = {{"autoContinue", true}, {"command", command}, {"doJumpId", static_cast<int>(items.size()) + 1},
                 {"frame", frame}, {"params", json::array()}, {"type", "SimpleItem"}};
    for (double v : p) item["params"].push_back(std::isnan(v) ? json(nullptr) : json(v));
    if (frame == mav::FRAME_GLOBAL_RELATIVE_ALT) {
      // QGroundControl 4.x writes these beside params for items with a coordinate.
      item["AMSLAltAboveTerrain"] = nullptr;
      item["Altitude"] = p[6];
      item["AltitudeMode"] = 1;  // relative to home
    }
    items.push_back(std::move(item));
  }
  void waypoint(const MissionWaypoint& w, double hold_s, double radius_m) {
    add(mav::NAV_WAYPOINT, mav::FRAME_GLOBAL_RELATIVE_ALT,
        {hold_s, radius_m, 0.0, w.heading_deg, w.geo.lat_deg, w.geo.lon_deg, w.height_m});
  }
  void capture() {
    ++photos;
    add(mav::IMAGE_START_CAPTURE, mav::FRAME_MISSION, {0, 0, 1, static_cast<double>(photos), 0, 0, 0});
  }
};

void add_viewpoint(ItemList& l, const MissionWaypoint& w, const Mission& m, const QgcOptions& o) {
  if (o.autopilot == Autopilot::px4) {
    l.add(mav::DO_GIMBAL_MANAGER_PITCHYAW, mav::FRAME_MISSION, {w.gimbal_command_deg, 0.0, kNaN, kNaN, 8, 0, 0});
    l.waypoint(w, m.photo_hold_s, o.acceptance_radius_m);
    l.capture();
    return;
  }
  l.waypoint(w, m.photo_hold_s, o.acceptance_radius_m);
  l.add(mav::CONDITION_YAW, mav::FRAME_MISSION, {w.heading_deg, o.yaw_rate_dps, 0, 0, 0, 0, 0});
  l.add(mav::DO_MOUNT_CONTROL, mav::FRAME_MISSION, {w.gimbal_command_deg, 0, 0, 0, 0, 0, 2});
  l.waypoint(w, 0.0, o.acceptance_radius_m);
  l.capture();
}

}  // namespace

json qgc_plan(const Mission& m, const QgcOptions& o) {
  ItemList l;
  l.add(mav::NAV_TAKEOFF, mav::FRAME_GLOBAL_RELATIVE_ALT,
        {0, 0, 0, kNaN, m.home.lat_deg, m.home.lon_deg, m.takeoff_height_m});
  l.add(mav::DO_CHANGE_SPEED, mav::FRAME_MISSION, {1, m.speed_mps, -1, 0, 0, 0, 0});
  for (const auto& w : m.waypoints) {
    if (w.role == WaypointRole::viewpoint)
      add_viewpoint(l, w, m, o);
    else
      l.waypoint(w, 0.0, o.acceptance_radius_m);
  }
  // Land where the planned return ends (the hover above home); no RTL, which would first climb to
  // the controller's return altitude on a path nobody planned.
  if (m.ends_at_home)
    l.add(mav::NAV_LAND, mav::FRAME_GLOBAL_RELATIVE_ALT, {0, 0, 0, kNaN, m.home.lat_deg, m.home.lon_deg, 0});

  json mission = {{"version", 2},
                  {"firmwareType", o.autopilot == Autopilot::px4 ? mav::AUTOPILOT_PX4 : mav::AUTOPILOT_ARDUPILOTMEGA},
                  {"vehicleType", mav::TYPE_QUADROTOR},
                  {"cruiseSpeed", m.speed_mps},
                  {"hoverSpeed", m.speed_mps},
                  {"globalPlanAltitudeMode", 1},
                  // QGroundControl shows this on the map; the altitude is the ellipsoidal height of
                  // home (QGC expects AMSL, but only draws it: items fly relative to home, frame 3).
                  {"plannedHomePosition", {m.home.lat_deg, m.home.lon_deg, m.home.height_m}},
                  {"items", l.items}};
  // The airspace as QGroundControl's fence polygons ([lat, lon] vertices, the ring left open): the
  // fence an inclusion, each keep-out an exclusion (QGC's polygons have no heights: mission_check
  // says what that leaves out).
  json polygons = json::array();
  for (const MissionArea& a : m.areas) {
    json ring = json::array();
    for (const GeoPoint& g : a.ring) ring.push_back({g.lat_deg, g.lon_deg});
    polygons.push_back({{"inclusion", a.inclusion}, {"polygon", ring}, {"version", 1}});
  }
  return {{"fileType", "Plan"},
          {"version", 1},
          {"groundStation", "QGroundControl"},
          {"mission", mission},
          {"geoFence", {{"circles", json::array()}, {"polygons", polygons}, {"version", 2}}},
          {"rallyPoints", {{"points", json::array()}, {"version", 2}}}};
}

void write_qgc_plan(const std::filesystem::path& path, const json& plan) { write_text_file(path, plan.dump(4) + "\n"); }

}  // namespace fcplan::io
