// Building the mission from a plan folder: georeferenced waypoints in flight order, home, return.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/mission.hpp"

namespace fcplan::io {
namespace {

using nlohmann::json;

// A number stored as a JSON number or as text (config_values() writes text).
std::optional<double> as_number(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    try {
      std::size_t used = 0;
      const std::string s = v.get<std::string>();
      const double d = std::stod(s, &used);
      if (used == s.size() && std::isfinite(d)) return d;
    } catch (const std::exception&) {
    }
  }
  return std::nullopt;
}

// A config value "section.key" from the report's "parameters" (the flat map of config_values(),
// or nested sections) or "config".
std::optional<double> report_param(const json& r, const std::string& section, const std::string& key) {
  for (const char* top : {"parameters", "config"}) {
    if (!r.contains(top) || !r[top].is_object()) continue;
    const json& p = r[top];
    if (p.contains(section + "." + key)) return as_number(p[section + "." + key]);
    if (p.contains(section) && p[section].is_object() && p[section].contains(key)) return as_number(p[section][key]);
  }
  return std::nullopt;
}

std::optional<Vec3> as_vec3(const json& v) {
  if (!v.is_array() || v.size() != 3) return std::nullopt;
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const auto d = as_number(v[i]);
    if (!d) return std::nullopt;
    out[i] = *d;
  }
  return out;
}

std::optional<Vec3> report_offset(const json& r) {
  if (r.contains("cloud") && r["cloud"].is_object() && r["cloud"].contains("offset_m"))
    return as_vec3(r["cloud"]["offset_m"]);
  if (r.contains("offset_m")) return as_vec3(r["offset_m"]);
  return std::nullopt;
}

// The airspace of report.json's parameters (config_json's nesting); InputError naming the entry when
// it does not read back.
Airspace report_airspace(const json& r, const std::string& file) {
  Airspace a;
  if (!r.contains("parameters") || !r["parameters"].is_object() || !r["parameters"].contains("airspace")) return a;
  const json& j = r["parameters"]["airspace"];
  const auto bad = [&](const std::string& key) {
    return InputError(file + ": parameters.airspace." + key + " does not read back; rewrite the plan with `fcplan plan`");
  };
  const auto ring = [&](const json& v, const std::string& key) {
    Ring out;
    if (!v.is_array()) throw bad(key);
    for (const json& p : v) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) throw bad(key);
      out.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    return out;
  };
  try {
    if (j.contains("keep_out_boxes_m") && !j["keep_out_boxes_m"].is_null())
      for (const json& b : j.at("keep_out_boxes_m")) a.keep_out_boxes_m.push_back(b.get<std::array<double, 6>>());
    if (j.contains("keep_out_prisms") && !j["keep_out_prisms"].is_null())
      for (std::size_t i = 0; i < j["keep_out_prisms"].size(); ++i) {
        const json& p = j["keep_out_prisms"][i];
        a.keep_out_prisms.push_back({ring(p.at("polygon"), "keep_out_prisms[" + std::to_string(i) + "].polygon"),
                                     p.at("floor_m").get<double>(), p.at("ceiling_m").get<double>()});
      }
    if (j.contains("fence_m") && !j["fence_m"].is_null()) a.fence_m = ring(j["fence_m"], "fence_m");
    if (j.contains("ceiling_m") && j["ceiling_m"].is_number()) a.ceiling_m = j["ceiling_m"].get<double>();
  } catch (const json::exception&) {
    throw bad("");
  }
  return a;
}

// The airspace's limits as geodetic rings with heights above home.
std::vector<MissionArea> mission_areas(const Airspace& a, const Georeference& georef, const Vec3& home_m) {
  std::vector<MissionArea> out;
  const auto geo_ring = [&](const Ring& ring) {
    std::vector<GeoPoint> g;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) g.push_back(georef.to_geodetic(Vec3(ring[i][0], ring[i][1], home_m.z())));
    return g;
  };
  if (!a.fence_m.empty()) out.push_back({"fence", true, geo_ring(a.fence_m), std::nullopt, a.ceiling_m});
  for (std::size_t i = 0; i < a.keep_out_boxes_m.size(); ++i) {
    const auto& b = a.keep_out_boxes_m[i];
    const Ring r{{b[0], b[1]}, {b[3], b[1]}, {b[3], b[4]}, {b[0], b[4]}, {b[0], b[1]}};
    out.push_back({"keep_out_boxes_m[" + std::to_string(i) + "]", false, geo_ring(r), b[2] - home_m.z(), b[5] - home_m.z()});
  }
  for (std::size_t i = 0; i < a.keep_out_prisms.size(); ++i) {
    const KeepOutPrism& p = a.keep_out_prisms[i];
    out.push_back({"keep_out_prisms[" + std::to_string(i) + "]", false, geo_ring(p.polygon), p.floor_m - home_m.z(),
                   p.ceiling_m - home_m.z()});
  }
  return out;
}

}  // namespace

PlanFolder read_plan_folder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir))
    throw InputError(dir.string() + ": not a folder; give the plan folder written by `fcplan plan`");
  PlanFolder plan;
  plan.viewpoints = read_viewpoints_csv((dir / "viewpoints.csv").string());
  plan.path = read_path_csv((dir / "path.csv").string());
  const fs::path report = dir / "report.json";
  if (fs::exists(report)) {
    std::ifstream in(report);
    json r;
    try {
      in >> r;
    } catch (const json::exception& e) {
      throw InputError(report.string() + ": not valid JSON (" + e.what() + ")");
    }
    plan.has_report = true;
    plan.v_max_mps = report_param(r, "limits", "v_max_mps");
    plan.yaw_rate_max_radps = report_param(r, "limits", "yaw_rate_max_radps");
    plan.cloud_offset_m = report_offset(r);
    plan.airspace = report_airspace(r, report.string());
    if (r.contains("violations") && r["violations"].is_array())
      for (const auto& v : r["violations"])
        plan.violations.push_back(v.is_string() ? v.get<std::string>() : v.dump());
  }
  return plan;
}

bool plan_in_utm_coordinates(const PlanFolder& plan) {
  const auto utm_like = [](const Vec3& p) {
    return p.x() >= 100000.0 && p.x() <= 900000.0 && p.y() >= 0.0 && p.y() <= 10000000.0;
  };
  if (plan.path.empty()) return false;
  for (const auto& w : plan.path)
    if (!utm_like(w.pose.position)) return false;
  for (const auto& v : plan.viewpoints)
    if (!utm_like(v.pose.position)) return false;
  return true;
}

Autopilot parse_autopilot(const std::string& name) {
  if (name == "px4") return Autopilot::px4;
  if (name == "ardupilot") return Autopilot::ardupilot;
  throw InputError("--autopilot \"" + name + "\": expected px4 or ardupilot");
}

std::string to_string(Autopilot a) { return a == Autopilot::px4 ? "px4" : "ardupilot"; }

Mission build_mission(const PlanFolder& plan, const Georeference& georef, const MissionOptions& o) {
  if (plan.path.empty()) throw InputError("path.csv: no waypoints; the plan has no flight to export");
  if (!(o.speed_mps > 0.0)) throw InputError("speed must be > 0 m/s (limits.v_max_mps or --speed)");
  if (!(o.takeoff_height_m >= 0.0)) throw InputError("--takeoff-height must be >= 0 m");
  if (!(o.photo_hold_s >= 0.0)) throw InputError("--hold must be >= 0 s");
  if (!(o.gimbal_pitch_min_deg < o.gimbal_pitch_max_deg))
    throw InputError("--gimbal-pitch-range MIN,MAX needs MIN < MAX");

  Mission m;
  m.speed_mps = o.speed_mps;
  m.takeoff_height_m = o.takeoff_height_m;
  m.photo_hold_s = o.photo_hold_s;
  m.gimbal_pitch_min_deg = o.gimbal_pitch_min_deg;
  m.gimbal_pitch_max_deg = o.gimbal_pitch_max_deg;
  m.georeference = georef.describe();
  const auto& path = plan.path;
  m.home_m = o.home_m.value_or(path.front().pose.position);
  m.home = georef.to_geodetic(m.home_m);
  m.starts_at_home = (path.front().pose.position - m.home_m).norm() <= o.home_tolerance_m;
  m.end_distance_to_home_m = (path.back().pose.position - m.home_m).norm();
  m.ends_at_home = path.size() > 1 && m.end_distance_to_home_m <= o.home_tolerance_m;

  const auto make = [&](WaypointRole role, const Vec3& p, const Pose& pose, int row) {
    MissionWaypoint w;
    w.role = role;
    w.local_m = p;
    w.geo = georef.to_geodetic(p);
    // Relative altitude as the controller measures it: the ellipsoidal height difference to home
    // (not local z, which departs from it by the Earth's curvature, ~2 cm at 500 m).
    w.height_m = w.geo.height_m - m.home.height_m;
    w.heading_deg = georef.heading_deg(p, pose.yaw_rad);
    w.gimbal_pitch_deg = rad2deg(pose.pitch_rad);
    w.gimbal_command_deg = std::clamp(w.gimbal_pitch_deg, o.gimbal_pitch_min_deg, o.gimbal_pitch_max_deg);
    w.path_row = row;
    return w;
  };

  const int n = static_cast<int>(path.size());
  const int first = m.starts_at_home ? 1 : 0;              // row 0 at home is the takeoff climb
  const int last = m.ends_at_home ? n - 2 : n - 1;         // the last row at home is the landing
  std::set<int> visited;
  for (int r = first; r <= last; ++r) {
    const Waypoint& wp = path[r];
    if (wp.viewpoint >= static_cast<int>(plan.viewpoints.size()))
      throw InputError("path.csv row " + std::to_string(r + 1) + ": viewpoint " + std::to_string(wp.viewpoint) +
                       " but viewpoints.csv has " + std::to_string(plan.viewpoints.size()) +
                       " rows; the two files are not from the same plan");
    if (wp.viewpoint >= 0) {
      // The camera pose of the photo is the viewpoint's (viewpoints.csv); the path visits it.
      const Pose& vp = plan.viewpoints[wp.viewpoint].pose;
      MissionWaypoint w = make(WaypointRole::viewpoint, vp.position, vp, r);
      w.viewpoint = wp.viewpoint;
      visited.insert(wp.viewpoint);
      m.waypoints.push_back(w);
    } else {
      m.waypoints.push_back(make(r == 0 ? WaypointRole::start : WaypointRole::pass_through, wp.pose.position, wp.pose, r));
    }
  }
  if (m.ends_at_home) {
    // Hover above home facing the planned final heading, then land (the takeoff climb reversed).
    MissionWaypoint w = make(WaypointRole::home_hover, m.home_m, path.back().pose, n - 1);
    w.geo.height_m = m.home.height_m + o.takeoff_height_m;
    w.height_m = o.takeoff_height_m;
    w.local_m = georef.to_local(w.geo);
    m.waypoints.push_back(w);
  }
  for (int v = 0; v < static_cast<int>(plan.viewpoints.size()); ++v)
    if (!visited.count(v)) m.viewpoints_not_on_path.push_back(v);
  m.areas = mission_areas(plan.airspace, georef, m.home_m);
  m.ceiling_height_m = plan.airspace.ceiling_m;
  return m;
}

}  // namespace fcplan::io
