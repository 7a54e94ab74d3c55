// Mission limit checks and the flight-time estimate (checks.hpp).
#include "fcplan/io/mission/checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/core/angles.hpp"

namespace fcplan::io {
namespace {

std::string fixed(double v, int digits = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// "viewpoint 12 (path row 31)" / "photo 4 at t = 31.2 s" / "pass-through point (path row 7)" / ...
std::string name_of(const MissionWaypoint& w) {
  const std::string where = w.path_row >= 0 ? " (path row " + std::to_string(w.path_row) + ")"
                                            : " (t = " + fixed(w.t_s) + " s)";
  switch (w.role) {
    case WaypointRole::photo:
      return (w.viewpoint >= 0 ? "viewpoint " + std::to_string(w.viewpoint) : "photo " + std::to_string(w.photo)) + where;
    case WaypointRole::home_hover: return "the hover above home";
    case WaypointRole::start: return "the start";
    default: return (w.path_row >= 0 ? "pass-through point" : "waypoint") + where;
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
  Vec3 prev = m.takeoff_top_m;
  for (const auto& w : m.waypoints) {
    const double d = (w.local_m - prev).norm();
    c.length_m += d;
    // In follow mode every waypoint's radius is at most half its legs (mission::follow_trajectory).
    if (m.mode == FlightMode::path && d < lim.acceptance_radius_m)
      add(c, "short_leg", name_of(w) + " is " + fixed(d, 2) + " m from the previous waypoint, inside the " +
          fixed(lim.acceptance_radius_m) + " m acceptance radius: the controller may count it reached early; "
          "lower the controller's waypoint radius or --acceptance-radius", &w);
    if (d > lim.max_leg_m)
      add(c, "long_leg", name_of(w) + " is " + fixed(d, 0) + " m from the previous waypoint (over " +
          fixed(lim.max_leg_m, 0) + " m); check the origin, --heading and --utm", &w);
    prev = w.local_m;
  }
  c.length_m += m.takeoff_height_m;
  if (m.ends_at_home && !m.waypoints.empty()) c.length_m += m.waypoints.back().height_m;
}

void check_gimbal(const Mission& m, MissionCheck& c) {
  for (const auto& w : m.waypoints) {
    if (w.photo < 0 || std::abs(w.gimbal_pitch_deg - w.gimbal_command_deg) <= kGimbalSlackDeg) continue;
    const bool up = w.gimbal_pitch_deg > m.gimbal_pitch_max_deg;
    add(c, "gimbal_range", name_of(w) + ": planned gimbal pitch " + fixed(w.gimbal_pitch_deg) + " deg is " +
        (up ? "above" : "below") + " the gimbal's " + (up ? "maximum " : "minimum ") +
        fixed(up ? m.gimbal_pitch_max_deg : m.gimbal_pitch_min_deg) + " deg; exported clamped to " +
        fixed(w.gimbal_command_deg) + " deg (--force), so this photo will not see all it was planned to (replan "
        "with camera.pitch_max_deg/pitch_min_deg inside the gimbal's range)", &w);
  }
}

std::vector<std::string> controller_settings(const Mission& m, const std::string& format, Autopilot autopilot,
                                             const mission::VehicleLimits& l, double acceptance_radius_m) {
  if (format != "qgc") return {};
  const std::string accel = fixed(l.a_max_mps2, 2), jerk = fixed(l.j_max_mps3, 2);
  if (autopilot == Autopilot::px4) {
    std::vector<std::string> s = {"MPC_ACC_HOR = " + accel + " (m/s^2, the estimate's acceleration)",
                                  "MPC_JERK_AUTO = " + jerk + " (m/s^3, the estimate's jerk)",
                                  "MPC_YAWRAUTO_MAX >= " + fixed(rad2deg(l.yaw_rate_max_radps), 0) + " (deg/s)"};
    if (m.mode == FlightMode::path)
      s.push_back("NAV_ACC_RAD: each waypoint carries its own acceptance radius (" + fixed(acceptance_radius_m) + " m)");
    return s;
  }
  const double radius = m.mode == FlightMode::path ? acceptance_radius_m : ardupilot_radius(m, l).radius_m;
  std::vector<std::string> s = {"WPNAV_RADIUS = " + fixed(100.0 * radius, 0) +
                                    " (cm; Copter ignores the waypoints' own radius" +
                                    (m.mode == FlightMode::path ? ")" : ": the radius the waypoints that do not stop may cut their corner by)"),
                                "WPNAV_ACCEL = " + fixed(100.0 * l.a_max_mps2, 0) + " (cm/s^2)",
                                "WPNAV_JERK = " + jerk + " (m/s^3)"};
  if (m.mode == FlightMode::trajectory)
    s.push_back("WP_YAW_BEHAVIOR = 0 (keep the commanded heading across waypoints: CONDITION_YAW turns it between photos)");
  return s;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

int default_max_items(const std::string& format, Autopilot autopilot) {
  if (format == "wpml") return 65536;
  if (format == "kml") return 0;  // no limit: a picture, not a mission
  return autopilot == Autopilot::px4 ? 500 : 700;
}

namespace {

// The mission as the vehicle model sees it: the takeoff's top, then the waypoints.
std::vector<mission::ModelWaypoint> model_waypoints(const Mission& m, const std::string& format,
                                                    double acceptance_radius_m) {
  std::vector<mission::ModelWaypoint> wps;
  if (m.waypoints.empty()) return wps;
  const auto& first = m.waypoints.front();
  wps.push_back({m.takeoff_top_m, m.speed_mps, true, 0.0, 0.0, first.yaw_rad, deg2rad(first.gimbal_command_deg)});
  const bool follow = m.mode == FlightMode::trajectory;
  for (const auto& w : m.waypoints) {
    mission::ModelWaypoint v;
    v.position = w.local_m;
    v.speed_mps = follow ? w.speed_mps : m.speed_mps;
    v.yaw_rad = w.yaw_rad;
    v.pitch_rad = deg2rad(w.gimbal_command_deg);
    if (follow) {
      v.corner_radius_m = w.corner_radius_m;
    } else {
      // Stop and go: every waypoint for DJI (toPointAndStop...), the viewpoints' holds for QGC.
      v.stop = format == "wpml" || w.photo >= 0;
      v.hold_s = w.photo >= 0 ? m.photo_hold_s : 0.0;
      v.corner_radius_m = acceptance_radius_m;
    }
    wps.push_back(v);
  }
  return wps;
}

double descent_of(const Mission& m) { return m.ends_at_home && !m.waypoints.empty() ? m.waypoints.back().height_m : 0.0; }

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

mission::SharedRadius ardupilot_radius(const Mission& m, const mission::VehicleLimits& limits) {
  std::vector<double> balls{0.0};  // the takeoff's top is a stop
  for (const auto& w : m.waypoints) balls.push_back(w.ball_radius_m);
  auto r = mission::choose_shared_radius(model_waypoints(m, "qgc", 0.0), balls, kArduPilotStopHoldS,
                                         m.takeoff_height_m, descent_of(m), limits);
  if (!r.stop.empty()) r.stop.erase(r.stop.begin());  // per mission waypoint
  return r;
}

mission::FlightEstimate estimate_mission(const Mission& m, const std::string& format, Autopilot autopilot,
                                         const mission::VehicleLimits& limits, double acceptance_radius_m) {
  if (m.mode == FlightMode::trajectory && format == "qgc" && autopilot == Autopilot::ardupilot)
    return ardupilot_radius(m, limits).estimate;
  return mission::estimate_flight(model_waypoints(m, format, acceptance_radius_m), m.takeoff_height_m, descent_of(m),
                                  limits);
}

int drop_idle_speed_changes(Mission& m, const mission::VehicleLimits& limits) {
  if (m.mode != FlightMode::trajectory) return 0;
  // A higher cruise speed never makes a leg slower, so an unchanged total means every leg is.
  constexpr double kSameS = 1e-3;
  const auto flights = [&] {
    return std::pair{estimate_mission(m, "qgc", Autopilot::px4, limits, 0.0).total_s(),
                     estimate_mission(m, "qgc", Autopilot::ardupilot, limits, 0.0).total_s()};
  };
  const auto before = flights();
  int dropped = 0;
  auto& w = m.waypoints;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const double in_force = k == 0 ? m.speed_mps : w[k - 1].speed_mps, wanted = w[k].speed_mps;
    if (!(in_force > wanted)) continue;  // only a slower speed can be out of reach
    std::size_t end = k;  // the legs that keep the new speed
    while (end + 2 < w.size() && w[end + 1].speed_mps == wanted) ++end;
    for (std::size_t q = k; q <= end; ++q) w[q].speed_mps = in_force;
    const auto after = flights();
    if (std::abs(after.first - before.first) <= kSameS && std::abs(after.second - before.second) <= kSameS) {
      ++dropped;
      continue;
    }
    for (std::size_t q = k; q <= end; ++q) w[q].speed_mps = wanted;
  }
  return dropped;
}

MissionCheck check_mission(const Mission& m, const MissionLimits& lim, const std::string& format, int items,
                           int max_items, const std::vector<int>& part_items) {
  MissionCheck c;
  c.format = format;
  c.items = items;
  c.part_items = part_items;
  c.max_items = max_items;
  c.waypoints = static_cast<int>(m.waypoints.size());
  if (!m.waypoints.empty()) c.min_height_m = c.max_height_m = m.waypoints.front().height_m;
  for (const auto& w : m.waypoints) {
    if (w.photo >= 0) c.photos += 1 + w.run_count;
    c.min_height_m = std::min(c.min_height_m, w.height_m);
    c.max_height_m = std::max(c.max_height_m, w.height_m);
  }
  if (part_items.size() > 1) {
    std::string sizes;
    for (std::size_t k = 0; k < part_items.size(); ++k) sizes += (k ? ", " : "") + std::to_string(part_items[k]);
    add(c, "split", format + ": " + std::to_string(items) + " mission items, more than the " + std::to_string(max_items) +
        " the controller accepts: written as " + std::to_string(part_items.size()) + " missions (" + sizes +
        " items) that continue one another; each but the last ends hovering at its last waypoint: upload the next "
        "there and continue in mission mode (or raise --max-items if your controller stores more)");
  } else if (max_items > 0 && items > max_items) {
    add(c, "item_count", format + ": " + std::to_string(items) + " mission items, more than the " +
        std::to_string(max_items) + " the controller accepts; split the mission or raise --max-items if your "
        "controller stores more");
  }
  if (!m.ends_at_home)
    add(c, "no_return", "THE PATH DOES NOT RETURN HOME: its last point is " + fixed(m.end_distance_to_home_m) +
        " m from home, so the mission ends hovering there with no landing (no straight return is invented, it "
        "could cross the structure); replan with planning.return_home=true or fly back by hand");
  if (!m.starts_at_home && !m.waypoints.empty())
    add(c, "start_not_home", "the path starts " + fixed((m.start_m - m.home_m).norm()) +
        " m from home (--home): the first leg from home to the start was not planned around obstacles",
        &m.waypoints.front());
  for (int v : m.viewpoints_not_on_path)
    add(c, "viewpoint_missing", "viewpoint " + std::to_string(v) +
        " is not on the path: no photo is taken there; the plan folder's files may be inconsistent");
  check_airspace(m, format, c);
  check_heights(m, lim, c);
  check_legs(m, lim, c);
  check_gimbal(m, c);
  c.estimate = estimate_mission(m, format == "kml" ? "qgc" : format, lim.autopilot, lim.vehicle, lim.acceptance_radius_m);
  c.controller_settings = controller_settings(m, format, lim.autopilot, lim.vehicle, lim.acceptance_radius_m);
  return c;
}

// The camera runs' photos (follow mode): how many, and how far the aim the mission gives them (the
// even turns between aim points, at the photo's instant) lies from their planned pitch and heading.
nlohmann::json run_figures(const Mission& m) {
  std::vector<double> pitch, heading;
  const auto& w = m.waypoints;
  std::size_t a = 0;  // the aim point at or before the photo
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (w[k].photo < 0 || w[k].run_count <= 0) continue;
    for (int i = 1; i <= w[k].run_count; ++i) {
      const mission::Photo& p = m.photos[static_cast<std::size_t>(w[k].photo + i)];
      while (a + 1 < w.size() && w[a + 1].t_s <= p.t_s) ++a;
      while (a > 0 && !w[a].aim) --a;
      std::size_t b = a + 1;
      while (b < w.size() && !w[b].aim) ++b;
      if (b >= w.size()) continue;
      const double u = std::clamp((p.t_s - w[a].t_s) / std::max(w[b].t_s - w[a].t_s, 1e-9), 0.0, 1.0);
      const double aim_pitch = w[a].gimbal_command_deg + u * (w[b].gimbal_command_deg - w[a].gimbal_command_deg);
      const double aim_yaw = w[a].yaw_rad + u * (w[b].yaw_rad - w[a].yaw_rad);
      pitch.push_back(std::abs(rad2deg(p.pose.pitch_rad) - aim_pitch));
      heading.push_back(std::abs(rad2deg(angle_diff(p.pose.yaw_rad, aim_yaw))));
    }
  }
  const auto stats = [](std::vector<double> v) {
    if (v.empty()) return nlohmann::json(nullptr);
    std::sort(v.begin(), v.end());
    return nlohmann::json{{"median", v[v.size() / 2]}, {"p95", v[(v.size() - 1) * 95 / 100]}, {"max", v.back()}};
  };
  return {{"photos", pitch.size()}, {"pitch_error_deg", stats(pitch)}, {"heading_error_deg", stats(heading)}};
}

std::string check_to_json(const std::vector<MissionCheck>& checks, const Mission& m) {
  nlohmann::json j;
  j["georeference"] = m.georeference;
  j["home"] = {{"lat_deg", m.home.lat_deg}, {"lon_deg", m.home.lon_deg}, {"height_m", m.home.height_m},
               {"local_m", {m.home_m.x(), m.home_m.y(), m.home_m.z()}}, {"from", m.home_from}};
  j["takeoff"] = {{"height_m", m.takeoff_height_m}, {"to_start", m.takeoff_to_start}};
  j["mode"] = to_string(m.mode);
  j["ends_at_home"] = m.ends_at_home;
  j["speed_mps"] = m.speed_mps;
  j["gimbal_pitch_range_deg"] = {m.gimbal_pitch_min_deg, m.gimbal_pitch_max_deg};
  j["photos"] = m.photos.size();
  j["photos_from"] = m.photos_from;
  j["trajectory_execution_time_s"] = m.trajectory_time_s ? nlohmann::json(*m.trajectory_time_s) : nlohmann::json(nullptr);
  if (m.mode == FlightMode::trajectory)
    j["follow"] = {{"tolerance_m", m.follow.tolerance_m}, {"max_deviation_m", m.follow.max_deviation_m},
                   {"min_leg_clearance_m", number(m.follow.min_leg_clearance_m)},
                   {"clearance_checked", m.follow.clearance_checked}, {"samples", m.follow.samples},
                   {"forced_legs", m.follow.forced_legs}, {"runs", run_figures(m)}};
  for (const auto& c : checks) {
    nlohmann::json f = {{"format", c.format}, {"items", c.items}, {"max_items", c.max_items},
                        {"parts", std::max<std::size_t>(1, c.part_items.size())},
                        {"waypoints", c.waypoints}, {"photos", c.photos}, {"length_m", c.length_m},
                        {"min_height_m", c.min_height_m}, {"max_height_m", c.max_height_m}};
    if (c.part_items.size() > 1) f["part_items"] = c.part_items;
    f["estimated_flight_s"] = c.estimate.total_s();
    f["estimated_flight_without_takeoff_landing_s"] = c.estimate.without_takeoff_landing_s();
    f["estimate"] = {{"takeoff_s", c.estimate.takeoff_s}, {"legs_s", c.estimate.legs_s},
                     {"holds_s", c.estimate.holds_s}, {"landing_s", c.estimate.landing_s},
                     {"stops", c.estimate.stops}, {"slowest_corner_mps", number(c.estimate.slowest_corner_mps)}};
    f["controller_settings"] = c.controller_settings;
    f["warnings"] = nlohmann::json::array();
    for (const auto& w : c.warnings)
      f["warnings"].push_back({{"code", w.code}, {"message", w.message}, {"path_row", w.path_row},
                               {"viewpoint", w.viewpoint}});
    j["exports"].push_back(f);
  }
  return j.dump(2) + "\n";
}

}  // namespace fcplan::io
