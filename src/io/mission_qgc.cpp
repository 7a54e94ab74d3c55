// The QGroundControl plan writer. Sources for the command parameters (MAVLink common message set,
// mavlink.io/en/messages/common.html, and the autopilots' documentation):
//  - MAV_CMD_NAV_TAKEOFF 22: p4 yaw (NaN = unchanged), p5-7 lat, lon, alt.
//  - MAV_CMD_NAV_WAYPOINT 16: p1 hold time s, p2 acceptance radius m, p3 pass radius (0 = through
//    the point), p4 yaw deg clockwise from north (PX4 turns to it; ArduPilot Copter ignores it and
//    its acceptance radius, using WPNAV_RADIUS: ardupilot.org copter mission-command-list).
//  - MAV_CMD_DO_CHANGE_SPEED 178: p1 speed type (1 = ground speed), p2 speed m/s, p3 throttle (-1 =
//    no change); the speed persists until changed.
//  - MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW 1000 (PX4): p1 pitch deg (up > 0), p2 yaw deg (relative to
//    the vehicle unless YAW_LOCK), p3/p4 pitch/yaw rates deg/s (NaN = unset; "an angle as well as a
//    desired angular rate can be used to get to this angle at a certain angular rate"), p5
//    GIMBAL_MANAGER_FLAGS (PITCH_LOCK 8: pitch relative to the horizon), p7 gimbal device id (0 = all).
//  - MAV_CMD_DO_MOUNT_CONTROL 205 (ArduPilot): p1 pitch deg, p2 roll deg, p3 yaw deg (body frame),
//    p7 MAV_MOUNT_MODE (2 = MAVLINK_TARGETING).
//  - MAV_CMD_CONDITION_YAW 115 (ArduPilot): p1 angle deg from north, p2 rate deg/s, p3 direction
//    (-1 counter-clockwise, 1 clockwise, 0 the shorter way), p4 0 = absolute.
//  - MAV_CMD_IMAGE_START_CAPTURE 2000: p1 camera id (0 = all), p2 interval s ("desired elapsed
//    time between two consecutive pictures"), p3 total images (1 for a single photo), p4 capture
//    sequence number from 1 (single capture only; stops double captures on resend). A run follows
//    the waypoint's single photo: ArduPilot's AP_Camera takes a run's photo once the interval has
//    passed since the last photo (AP_Camera_Backend::update), so the first comes one interval
//    after the waypoint's.
//  - MAV_CMD_NAV_LAND 21: p4 yaw, p5-7 lat, lon, alt.
//
// When the do-commands run: PX4 executes the items between two waypoints once the first waypoint
// is reached, so PX4 gets waypoint -> capture -> gimbal for the next stretch. ArduPilot's
// AP_Mission starts the do-commands that follow a navigation command as soon as that command
// starts (while flying to it), and CONDITION_YAW gates only the do-commands after it within that
// leg (ArduPilot issue #33238). So what ArduPilot must do on reaching waypoint k is written after
// waypoint k + 1 (it starts when k is reached), CONDITION_YAW last; in path mode a viewpoint is
// flown to twice (the second time reached at once) so that its capture fires there.
// Follow mode on ArduPilot relies on WP_YAW_BEHAVIOR = 0: Copter then keeps a CONDITION_YAW turn
// going across waypoints (ModeAuto::wp_start resets the heading mode only otherwise).
#include "fcplan/io/mission/qgc_plan.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "fcplan/core/angles.hpp"
#include "fcplan/io/output_dir.hpp"

namespace fcplan::io {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The acceptance radius of a follow-mode stop (the last waypoint): the landing starts from there.
constexpr double kStopRadiusM = 0.5;

struct Item {
  int command = 0;
  int frame = mav::FRAME_MISSION;
  std::array<double, 7> p{};
};
using Items = std::vector<Item>;

// A piece of the item list that a mission part may start with: its items, and what a part that
// starts with it needs first (the speed, gimbal and heading state the flight carries into it).
struct Unit {
  Items items, resume;
};

struct Units {
  Items head;               // takeoff and the first settings
  std::vector<Unit> units;  // one per waypoint
  Items tail;               // the landing
};

Item waypoint(const MissionWaypoint& w, double hold_s, double radius_m) {
  return {mav::NAV_WAYPOINT, mav::FRAME_GLOBAL_RELATIVE_ALT,
          {hold_s, radius_m, 0.0, w.heading_deg, w.geo.lat_deg, w.geo.lon_deg, w.height_m}};
}
Item speed(double mps) { return {mav::DO_CHANGE_SPEED, mav::FRAME_MISSION, {1, mps, -1, 0, 0, 0, 0}}; }
Item capture(int number) { return {mav::IMAGE_START_CAPTURE, mav::FRAME_MISSION, {0, 0, 1, double(number), 0, 0, 0}}; }
// A run of `count` photos, one every `interval_s` after the one just taken (the sequence number
// is 0: "only valid for single-capture").
Item capture_run(int count, double interval_s) {
  return {mav::IMAGE_START_CAPTURE, mav::FRAME_MISSION, {0, interval_s, double(count), 0, 0, 0, 0}};
}
Item gimbal_px4(double pitch_deg, double rate_dps) {
  return {mav::DO_GIMBAL_MANAGER_PITCHYAW, mav::FRAME_MISSION, {pitch_deg, 0.0, rate_dps, kNaN, 8, 0, 0}};
}
Item mount(double pitch_deg) { return {mav::DO_MOUNT_CONTROL, mav::FRAME_MISSION, {pitch_deg, 0, 0, 0, 0, 0, 2}}; }
Item yaw_to(double heading_deg, double rate_dps, int direction) {
  return {mav::CONDITION_YAW, mav::FRAME_MISSION, {heading_deg, rate_dps, double(direction), 0, 0, 0, 0}};
}
void append(Items& to, const Items& more) { to.insert(to.end(), more.begin(), more.end()); }

Items takeoff(const Mission& m) {
  return {{mav::NAV_TAKEOFF, mav::FRAME_GLOBAL_RELATIVE_ALT,
           {0, 0, 0, kNaN, m.home.lat_deg, m.home.lon_deg, m.takeoff_height_m}}};
}
Items landing(const Mission& m) {
  // Land where the planned return ends (above home); no RTL, which would first climb to the
  // controller's return altitude on a path nobody planned.
  if (!m.ends_at_home) return {};
  return {{mav::NAV_LAND, mav::FRAME_GLOBAL_RELATIVE_ALT, {0, 0, 0, kNaN, m.home.lat_deg, m.home.lon_deg, 0}}};
}

// ---- path mode: stop and hover at each viewpoint --------------------------------------------

Units path_units(const Mission& m, const QgcOptions& o) {
  Units u;
  u.head = takeoff(m);
  u.head.push_back(speed(m.speed_mps));
  int photos = 0;
  for (const auto& w : m.waypoints) {
    Unit unit;
    unit.resume = {speed(m.speed_mps)};
    const double r = o.acceptance_radius_m;
    if (w.photo < 0) {
      unit.items = {waypoint(w, 0.0, r)};
    } else if (o.autopilot == Autopilot::px4) {
      unit.items = {gimbal_px4(w.gimbal_command_deg, kNaN), waypoint(w, m.photo_hold_s, r), capture(++photos)};
    } else {
      unit.items = {waypoint(w, m.photo_hold_s, r), yaw_to(w.heading_deg, o.yaw_rate_dps, 0),
                    mount(w.gimbal_command_deg), waypoint(w, 0.0, r), capture(++photos)};
    }
    u.units.push_back(unit);
  }
  u.tail = landing(m);
  return u;
}

// ---- follow mode: fly through, turn the camera on the way -----------------------------------

class FollowItems {
 public:
  // The gimbal is commanded only towards an aim point whose pitch differs from the one in force by
  // kGimbalStepDeg or more: each command is an item, and at 8 m a degree moves the image centre by
  // 14 cm.
  FollowItems(const Mission& m, const QgcOptions& o) : m_(m), o_(o), pitch_(m.waypoints.size(), kNaN),
                                                       turn_(m.waypoints.size(), false) {
    double in_force = kNaN;
    for (std::size_t j = 0; j < m.waypoints.size(); ++j) {
      if (!aim_point(static_cast<int>(j))) continue;
      const double want = m.waypoints[j].gimbal_command_deg;
      turn_[j] = std::isnan(in_force) || std::abs(want - in_force) >= kGimbalStepDeg;
      if (turn_[j]) in_force = want;
      pitch_[j] = in_force;
    }
  }

  Units build() const {
    Units u;
    u.head = takeoff(m_);
    const int n = static_cast<int>(m_.waypoints.size());
    if (o_.autopilot == Autopilot::px4) {
      append(u.head, turn_towards_next(-1, true));
      for (int k = 0; k < n; ++k) u.units.push_back({px4_unit(k), turn_towards_next(k - 1, true)});
    } else {
      for (int k = 0; k < n; ++k) u.units.push_back({ardupilot_unit(k), turn_towards_next(k - 1, true)});
    }
    u.tail = landing(m_);
    if (o_.autopilot == Autopilot::ardupilot && n > 0) {
      // What happens on reaching the last waypoint starts with the next navigation command: the
      // landing, or that waypoint again (reached at once).
      if (u.tail.empty()) u.tail.push_back(waypoint(m_.waypoints.back(), 0.0, kStopRadiusM));
      append(u.tail, arrival(n - 1));
    }
    return u;
  }

 private:
  static constexpr double kGimbalStepDeg = 1.0;
  const MissionWaypoint& at(int k) const { return m_.waypoints[static_cast<std::size_t>(k)]; }
  // PX4 takes its heading from each waypoint, so only the gimbal's pitch needs aim points there;
  // ArduPilot's heading turns evenly between them too.
  bool aim_point(int k) const { return o_.autopilot == Autopilot::px4 ? at(k).pitch_aim : at(k).aim; }
  bool aimed(int k) const { return k >= 0 && aim_point(k); }
  // From waypoint k (or the takeoff's top, k = -1) towards the next aim point: its index, or -1.
  int next_aim(int k) const {
    for (int j = k + 1; j < static_cast<int>(m_.waypoints.size()); ++j)
      if (aim_point(j)) return j;
    return -1;
  }
  // The pitch the gimbal has at photo waypoint j, and whether it is turned for it.
  double pitch_at(int j) const { return pitch_[static_cast<std::size_t>(j)]; }
  bool turned_for(int j) const { return turn_[static_cast<std::size_t>(j)]; }
  double speed_from(int k) const { return k < 0 ? m_.speed_mps : at(k).speed_mps; }
  double radius(int k) const { return at(k).corner_radius_m > 0.0 ? at(k).corner_radius_m : kStopRadiusM; }

  // The speed of the leg from k, and the gimbal (and heading) towards the next aim point from k;
  // all of it when `all`, else only what changes at k: the speed when it differs from the leg
  // before, the camera at an aim point (the next one's turn starts there).
  Items turn_towards_next(int k, bool all) const {
    Items out;
    const int n = static_cast<int>(m_.waypoints.size());
    if (k + 1 < n && (all || std::abs(speed_from(k) - speed_from(k - 1)) > 1e-9)) out.push_back(speed(speed_from(k)));
    const int next = next_aim(k);
    if (next < 0 || !(all || aimed(k))) return out;
    const MissionWaypoint& p = at(next);
    const double t_from = k < 0 ? 0.0 : at(k).t_s;
    const double span = std::max(p.t_s - t_from, 1e-3);
    const bool turn = all || turned_for(next);
    if (o_.autopilot == Autopilot::px4) {
      const double change = k < 0 ? kNaN : std::abs(pitch_at(next) - pitch_at(k));
      if (turn) out.push_back(gimbal_px4(pitch_at(next), change > 0.01 ? change / span : kNaN));
      return out;
    }
    if (turn) out.push_back(mount(pitch_at(next)));
    // The heading turns by the planned yaw change (clockwise is a yaw decrease), at the rate that
    // ends it at the aim point; from the takeoff, the shorter way at the rate limit.
    if (k < 0) {
      out.push_back(yaw_to(p.heading_deg, o_.yaw_rate_dps, 0));
    } else {
      const double turn_deg = -rad2deg(p.yaw_rad - at(k).yaw_rad);
      out.push_back(yaw_to(p.heading_deg, std::max(std::abs(turn_deg) / span, 0.1), turn_deg >= 0.0 ? 1 : -1));
    }
    return out;
  }

  // What happens on reaching waypoint k: its photo, then the settings for what follows.
  Items arrival(int k) const {
    Items out;
    if (at(k).photo >= 0) out.push_back(capture(at(k).photo + 1));
    if (at(k).run_count > 0) out.push_back(capture_run(at(k).run_count, at(k).run_interval_s));
    append(out, turn_towards_next(k, false));
    return out;
  }

  Items px4_unit(int k) const {
    Items out = {waypoint(at(k), 0.0, radius(k))};
    append(out, arrival(k));
    return out;
  }

  // ArduPilot starts the items after waypoint k when it leaves k - 1: they are k - 1's arrival.
  Items ardupilot_unit(int k) const {
    const bool stop = static_cast<std::size_t>(k) < o_.stop_at.size() && o_.stop_at[static_cast<std::size_t>(k)];
    Items out = {waypoint(at(k), stop ? o_.stop_hold_s : 0.0, radius(k))};
    if (k == 0) append(out, turn_towards_next(-1, true));
    else append(out, arrival(k - 1));
    return out;
  }

  const Mission& m_;
  const QgcOptions& o_;
  std::vector<double> pitch_;  // per waypoint: at an aim point, the gimbal's pitch there
  std::vector<bool> turn_;     // per waypoint: at an aim point, whether the gimbal is turned for it
};

json to_json(const Items& items) {
  json out = json::array();
  for (const Item& it : items) {
    json item = {{"autoContinue", true}, {"command", it.command}, {"doJumpId", static_cast<int>(out.size()) + 1},
                 {"frame", it.frame}, {"params", json::array()}, {"type", "SimpleItem"}};
    for (double v : it.p) item["params"].push_back(std::isnan(v) ? json(nullptr) : json(v));
    if (it.frame == mav::FRAME_GLOBAL_RELATIVE_ALT) {
      // QGroundControl 4.x writes these beside params for items with a coordinate.
      item["AMSLAltAboveTerrain"] = nullptr;
      item["Altitude"] = it.p[6];
      item["AltitudeMode"] = 1;  // relative to home
    }
    out.push_back(std::move(item));
  }
  return out;
}

json plan_file(const Mission& m, const QgcOptions& o, const Items& items) {
  json mission = {{"version", 2},
                  {"firmwareType", o.autopilot == Autopilot::px4 ? mav::AUTOPILOT_PX4 : mav::AUTOPILOT_ARDUPILOTMEGA},
                  {"vehicleType", mav::TYPE_QUADROTOR},
                  {"cruiseSpeed", m.speed_mps},
                  {"hoverSpeed", m.speed_mps},
                  {"globalPlanAltitudeMode", 1},
                  // QGroundControl shows this on the map; the altitude is the ellipsoidal height of
                  // home (QGC expects AMSL, but only draws it: items fly relative to home, frame 3).
                  {"plannedHomePosition", {m.home.lat_deg, m.home.lon_deg, m.home.height_m}},
                  {"items", to_json(items)}};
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

// Part [a, b] of the units: the head or the resume state, the units, the tail at the end.
Items part(const Units& u, std::size_t a, std::size_t b) {
  Items out = a == 0 ? u.head : u.units[a].resume;
  for (std::size_t k = a; k <= b; ++k) append(out, u.units[k].items);
  if (b + 1 == u.units.size()) append(out, u.tail);
  return out;
}

}  // namespace

std::vector<json> qgc_plans(const Mission& m, const QgcOptions& o) {
  const Units u = m.mode == FlightMode::path ? path_units(m, o) : FollowItems(m, o).build();
  std::vector<json> plans;
  if (u.units.empty()) {
    Items all = u.head;
    append(all, u.tail);
    plans.push_back(plan_file(m, o, all));
    return plans;
  }
  // Parts as long as the limit allows, each ending after a whole waypoint's items.
  std::size_t a = 0;
  while (a < u.units.size()) {
    std::size_t b = a;
    if (o.max_items > 0)
      while (b + 1 < u.units.size() && static_cast<int>(part(u, a, b + 1).size()) <= o.max_items) ++b;
    else
      b = u.units.size() - 1;
    plans.push_back(plan_file(m, o, part(u, a, b)));
    a = b + 1;
  }
  return plans;
}

void write_qgc_plan(const std::filesystem::path& path, const json& plan) { write_text_file(path, plan.dump(4) + "\n"); }

}  // namespace fcplan::io
