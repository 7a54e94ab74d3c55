// Mission limit checks: what a flight controller or the rules will refuse, found before the field.
// Nothing is replanned; each finding names the waypoint or viewpoint and says what to do.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/io/mission/mission.hpp"

namespace fcplan::io {
namespace {

std::string fixed(double v, int digits = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// "viewpoint 12 (path row 31)" / "pass-through point (path row 7)" / "hover above home"
std::string name_of(const MissionWaypoint& w) {
  switch (w.role) {
    case WaypointRole::viewpoint:
      return "viewpoint " + std::to_string(w.viewpoint) + " (path row " + std::to_string(w.path_row) + ")";
    case WaypointRole::home_hover: return "the hover above home";
    case WaypointRole::start: return "the start (path row 0)";
    default: return "pass-through point (path row " + std::to_string(w.path_row) + ")";
  }
}

void add(MissionCheck& c, const std::string& code, const std::string& msg, const MissionWaypoint* w = nullptr) {
  MissionIssue i;
  i.code = code;
  i.message = msg;
  if (w) {
    i.path_row = w->path_row;
    i.viewpoint = w->viewpoint;
  }
  c.warnings.push_back(std::move(i));
}

void check_heights(const Mission& m, const MissionLimits& lim, MissionCheck& c) {
  for (const auto& w : m.waypoints) {
    // Below by more than a centimetre: a flight at the takeoff height (0.0 m) is not below it.
    if (w.height_m < -0.01)
      add(c, "below_home", name_of(w) + " is " + fixed(-w.height_m) +
          " m below the takeoff point; check --home and that the ground there is lower", &w);
    if (w.height_m > lim.max_height_m)
      add(c, "above_ceiling", name_of(w) + " is " + fixed(w.height_m) + " m above the takeoff point, over the " +
          fixed(lim.max_height_m, 0) + " m ceiling; check the local rules or take off from higher ground", &w);
  }
}

void check_legs(const Mission& m, const MissionLimits& lim, MissionCheck& c) {
  Vec3 prev = m.home_m + Vec3(0, 0, m.takeoff_height_m);
  for (const auto& w : m.waypoints) {
    const double d = (w.local_m - prev).norm();
    c.length_m += d;
    if (d < lim.acceptance_radius_m)
      add(c, "short_leg", name_of(w) + " is " + fixed(d, 2) + " m from the previous waypoint, inside the " +
          fixed(lim.acceptance_radius_m) + " m acceptance radius: the controller may count it reached early; "
          "lower the controller's waypoint radius or --acceptance-radius", &w);
    if (d > lim.max_leg_m)
      add(c, "long_leg", name_of(w) + " is " + fixed(d, 0) + " m from the previous waypoint (over " +
          fixed(lim.max_leg_m, 0) + " m); check the origin, --heading and --utm", &w);
    prev = w.local_m;
  }
  c.length_m += m.ends_at_home ? m.takeoff_height_m * 2.0 : m.takeoff_height_m;  // climb and descent
}

void check_gimbal(const Mission& m, MissionCheck& c) {
  for (const auto& w : m.waypoints) {
    if (w.role != WaypointRole::viewpoint || w.gimbal_pitch_deg == w.gimbal_command_deg) continue;
    const bool up = w.gimbal_pitch_deg > m.gimbal_pitch_max_deg;
    add(c, "gimbal_range", name_of(w) + ": planned gimbal pitch " + fixed(w.gimbal_pitch_deg) + " deg is " +
        (up ? "above" : "below") + " the gimbal's " + (up ? "maximum " : "minimum ") +
        fixed(up ? m.gimbal_pitch_max_deg : m.gimbal_pitch_min_deg) + " deg; exported clamped to " +
        fixed(w.gimbal_command_deg) + " deg, so this photo will not see all it was planned to (replan with "
        "camera.pitch_max_deg/pitch_min_deg inside the gimbal's range)", &w);
  }
}

}  // namespace

int default_max_items(const std::string& format, Autopilot autopilot) {
  if (format == "wpml") return 65536;
  if (format == "kml") return 0;  // no limit: a picture, not a mission
  return autopilot == Autopilot::px4 ? 500 : 700;
}

namespace {

// What of the plan's airspace the format cannot carry: DJI WPML has no fence field; QGroundControl's
// fence polygons have no heights (the ceiling, and a keep-out that does not span the flight's heights,
// are left to the controller's own parameters).
void check_airspace(const Mission& m, const std::string& format, MissionCheck& c) {
  if (m.areas.empty() && !m.ceiling_height_m) return;
  if (format == "wpml") {
    add(c, "airspace_not_in_file", "wpml: DJI WPML has no fence field: the plan's airspace (polygons: " +
        std::to_string(m.areas.size()) + (m.ceiling_height_m ? ", a ceiling of " +
        fixed(*m.ceiling_height_m) + " m" : "") + ") is not in mission.kmz; set the geofence and altitude limit "
        "in DJI Pilot 2 or FlightHub 2 by hand (mission.kml draws them)");
    return;
  }
  if (format != "qgc") return;
  if (m.ceiling_height_m)
    add(c, "airspace_not_in_file", "qgc: QGroundControl's fence polygons have no height: the ceiling of " +
        fixed(*m.ceiling_height_m) + " m above home is not in mission.plan; set it on the controller "
        "(PX4 GF_MAX_VER_DIST, ArduPilot FENCE_ALT_MAX)");
  for (const MissionArea& a : m.areas)
    if (!a.inclusion && ((a.floor_height_m && *a.floor_height_m > c.min_height_m) ||
                         (a.ceiling_height_m && *a.ceiling_height_m < c.max_height_m)))
      add(c, "airspace_not_in_file", "qgc: " + a.name + " is a keep-out from " + fixed(a.floor_height_m.value_or(0.0)) +
          " to " + fixed(a.ceiling_height_m.value_or(0.0)) + " m above home, but QGroundControl's exclusion "
          "polygon holds at every height: the controller may call a breach where the plan passes over or under it");
}

}  // namespace

MissionCheck check_mission(const Mission& m, const MissionLimits& lim, const std::string& format, int items,
                           int max_items) {
  MissionCheck c;
  c.format = format;
  c.items = items;
  c.max_items = max_items;
  c.waypoints = static_cast<int>(m.waypoints.size());
  if (!m.waypoints.empty()) c.min_height_m = c.max_height_m = m.waypoints.front().height_m;
  for (const auto& w : m.waypoints) {
    if (w.role == WaypointRole::viewpoint) ++c.photos;
    c.min_height_m = std::min(c.min_height_m, w.height_m);
    c.max_height_m = std::max(c.max_height_m, w.height_m);
  }
  if (max_items > 0 && items > max_items)
    add(c, "item_count", format + ": " + std::to_string(items) + " mission items, more than the " +
        std::to_string(max_items) + " the controller accepts; split the mission or raise --max-items if your "
        "controller stores more");
  if (!m.ends_at_home)
    add(c, "no_return", "THE PATH DOES NOT RETURN HOME: its last point is " + fixed(m.end_distance_to_home_m) +
        " m from home, so the mission ends hovering there with no landing (no straight return is invented, it "
        "could cross the structure); replan with planning.return_home=true or fly back by hand");
  if (!m.starts_at_home && !m.waypoints.empty())
    add(c, "start_not_home", "the path starts " + fixed((m.waypoints.front().local_m - m.home_m).norm()) +
        " m from home (--home): the first leg from home to the start was not planned around obstacles",
        &m.waypoints.front());
  for (int v : m.viewpoints_not_on_path)
    add(c, "viewpoint_missing", "viewpoint " + std::to_string(v) +
        " is not on the path: no photo is taken there; the plan folder's files may be inconsistent");
  check_airspace(m, format, c);
  check_heights(m, lim, c);
  check_legs(m, lim, c);
  check_gimbal(m, c);
  return c;
}

std::string check_to_json(const std::vector<MissionCheck>& checks, const Mission& m) {
  nlohmann::json j;
  j["georeference"] = m.georeference;
  j["home"] = {{"lat_deg", m.home.lat_deg}, {"lon_deg", m.home.lon_deg}, {"height_m", m.home.height_m},
               {"local_m", {m.home_m.x(), m.home_m.y(), m.home_m.z()}}};
  j["ends_at_home"] = m.ends_at_home;
  j["speed_mps"] = m.speed_mps;
  j["gimbal_pitch_range_deg"] = {m.gimbal_pitch_min_deg, m.gimbal_pitch_max_deg};
  for (const auto& c : checks) {
    nlohmann::json f = {{"format", c.format}, {"items", c.items}, {"max_items", c.max_items},
                        {"waypoints", c.waypoints}, {"photos", c.photos}, {"length_m", c.length_m},
                        {"min_height_m", c.min_height_m}, {"max_height_m", c.max_height_m}};
    f["warnings"] = nlohmann::json::array();
    for (const auto& w : c.warnings)
      f["warnings"].push_back({{"code", w.code}, {"message", w.message}, {"path_row", w.path_row},
                               {"viewpoint", w.viewpoint}});
    j["exports"].push_back(f);
  }
  return j.dump(2) + "\n";
}

}  // namespace fcplan::io
