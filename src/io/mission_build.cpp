// Building the mission from a plan folder: home, the takeoff, georeferenced waypoints in flight
// order, the return. The path mode's stop-and-go mission is built here; the follow mode's in
// mission_follow.cpp, on the same home and waypoint conventions (mission_home.hpp).
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/mission.hpp"
#include "fcplan/io/trajectory_files.hpp"
#include "mission_home.hpp"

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
const json* report_value(const json& r, const std::string& section, const std::string& key) {
  for (const char* top : {"parameters", "config"}) {
    if (!r.contains(top) || !r[top].is_object()) continue;
    const json& p = r[top];
    if (p.contains(section + "." + key)) return &p[section + "." + key];
    if (p.contains(section) && p[section].is_object() && p[section].contains(key)) return &p[section][key];
  }
  return nullptr;
}

std::optional<double> report_param(const json& r, const std::string& section, const std::string& key) {
  const json* v = report_value(r, section, key);
  return v ? as_number(*v) : std::nullopt;
}

std::optional<bool> report_flag(const json& r, const std::string& section, const std::string& key) {
  const json* v = report_value(r, section, key);
  if (!v) return std::nullopt;
  if (v->is_boolean()) return v->get<bool>();
  if (v->is_string()) {
    const std::string s = v->get<std::string>();
    if (s == "true") return true;
    if (s == "false") return false;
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

std::string report_text(const json& r, const char* a, const char* b) {
  if (r.contains(a) && r[a].is_object() && r[a].contains(b) && r[a][b].is_string()) return r[a][b].get<std::string>();
  return "";
}

Airspace report_airspace(const json& r, const std::string& file);

void read_report(const std::filesystem::path& report, PlanFolder& plan) {
  std::ifstream in(report);
  json r;
  try {
    in >> r;
  } catch (const json::exception& e) {
    throw InputError(report.string() + ": not valid JSON (" + e.what() + ")");
  }
  plan.has_report = true;
  plan.v_max_mps = report_param(r, "limits", "v_max_mps");
  plan.a_max_mps2 = report_param(r, "limits", "a_max_mps2");
  plan.j_max_mps3 = report_param(r, "limits", "j_max_mps3");
  plan.yaw_rate_max_radps = report_param(r, "limits", "yaw_rate_max_radps");
  plan.pitch_rate_max_radps = report_param(r, "limits", "pitch_rate_max_radps");
  plan.camera_pitch_min_deg = report_param(r, "camera", "pitch_min_deg");
  plan.camera_pitch_max_deg = report_param(r, "camera", "pitch_max_deg");
  plan.drone_radius_m = report_param(r, "scene", "drone_radius_m");
  plan.map_resolution_m = report_param(r, "scene", "map_resolution_m");
  plan.safe_margin_m = report_param(r, "viewpoints", "safe_margin_m");
  plan.has_ground = report_flag(r, "scene", "has_ground");
  plan.ground_z_m = report_param(r, "scene", "ground_z_m");
  if (r.contains("metrics") && r["metrics"].is_object() && r["metrics"].contains("execution_time_s"))
    plan.execution_time_s = as_number(r["metrics"]["execution_time_s"]);
  plan.cloud_offset_m = report_offset(r);
  plan.airspace = report_airspace(r, report.string());
  plan.input_cloud = report_text(r, "input", "cloud");
  if (plan.input_cloud.empty()) plan.input_cloud = report_text(r, "input", "path");
  if (r.contains("violations") && r["violations"].is_array())
    for (const auto& v : r["violations"]) plan.violations.push_back(v.is_string() ? v.get<std::string>() : v.dump());
}

// trajectory_pieces.json is written in the planner's local frame; the plan's CSV files are in the
// cloud's input frame (local + cloud offset). Shifting the constant terms moves it there.
Trajectory in_plan_frame(const Trajectory& local, const Vec3& offset) {
  std::vector<TrajectoryPiece> pieces = local.pieces();
  for (auto& p : pieces)
    for (int d = 0; d < 3; ++d) p.coefficients(0, d) += offset[d];
  Trajectory t(std::move(pieces));
  t.set_pitch_range(local.pitch_min_rad(), local.pitch_max_rad());
  return t;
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
  if (fs::exists(dir / "report.json")) read_report(dir / "report.json", plan);
  read_flight_files(dir, plan);
  return plan;
}

void read_flight_files(const std::filesystem::path& dir, PlanFolder& plan) {
  namespace fs = std::filesystem;
  plan.trajectory.reset();
  plan.photos.reset();
  if (fs::exists(dir / "trajectory_pieces.json"))
    plan.trajectory = in_plan_frame(read_trajectory_pieces_json(dir / "trajectory_pieces.json"),
                                    plan.cloud_offset_m.value_or(Vec3::Zero()));
  if (fs::exists(dir / "photos.csv")) plan.photos = read_photos_csv((dir / "photos.csv").string());
}

PlanFolder read_sortie(const PlanFolder& plan, const std::filesystem::path& sortie_dir) {
  PlanFolder s = plan;
  s.path = read_path_csv((sortie_dir / "path.csv").string());
  read_flight_files(sortie_dir, s);
  s.execution_time_s = s.trajectory ? std::optional<double>(s.trajectory->duration_s()) : std::nullopt;
  return s;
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

FlightMode parse_flight_mode(const std::string& name) {
  if (name == "trajectory") return FlightMode::trajectory;
  if (name == "path") return FlightMode::path;
  throw InputError("--follow \"" + name + "\": expected trajectory (fly the optimised trajectory without stopping) "
                   "or path (stop and go at each viewpoint)");
}

std::string to_string(FlightMode m) { return m == FlightMode::trajectory ? "trajectory" : "path"; }

Mission build_mission(const PlanFolder& plan, const Georeference& georef, const MissionOptions& o) {
  if (plan.path.empty()) throw InputError("path.csv: no waypoints; the plan has no flight to export");
  if (!(o.speed_mps > 0.0)) throw InputError("speed must be > 0 m/s (limits.v_max_mps or --speed)");
  if (!(o.photo_hold_s >= 0.0)) throw InputError("--hold must be >= 0 s");
  const auto& path = plan.path;
  Mission m = detail::start_mission(FlightMode::path, path.front().pose.position, path.back().pose.position, georef, o);
  m.ends_at_home = m.ends_at_home && path.size() > 1;  // a one-point path goes nowhere and back
  m.photos_from = "viewpoints";
  m.photo_hold_s = o.photo_hold_s;
  m.trajectory_time_s = plan.trajectory ? std::optional<double>(plan.trajectory->duration_s()) : plan.execution_time_s;
  const detail::WaypointMaker make(m, georef);

  const int n = static_cast<int>(path.size());
  const int first = m.starts_at_home ? 1 : 0;  // row 0 at (or right above) home is the takeoff
  const bool hover_replaces_end = m.ends_at_home && !m.takeoff_to_start;
  const int last = hover_replaces_end ? n - 2 : n - 1;  // the last row at home is the landing
  std::set<int> visited;
  for (int r = first; r <= last; ++r) {
    const Waypoint& wp = path[r];
    if (wp.viewpoint >= static_cast<int>(plan.viewpoints.size()))
      throw InputError("path.csv row " + std::to_string(r + 1) + ": viewpoint " + std::to_string(wp.viewpoint) +
                       " but viewpoints.csv has " + std::to_string(plan.viewpoints.size()) +
                       " rows; the two files are not from the same plan");
    MissionWaypoint w;
    if (wp.viewpoint >= 0) {
      // The camera pose of the photo is the viewpoint's (viewpoints.csv); the path visits it.
      const Pose& vp = plan.viewpoints[wp.viewpoint].pose;
      w = make(WaypointRole::photo, vp);
      w.photo = static_cast<int>(m.photos.size());
      w.viewpoint = wp.viewpoint;
      m.photos.push_back({-1.0, vp, wp.viewpoint});
      visited.insert(wp.viewpoint);
    } else {
      const bool above_home = m.ends_at_home && r == n - 1;
      w = make(r == 0 ? WaypointRole::start : above_home ? WaypointRole::home_hover : WaypointRole::pass_through, wp.pose);
    }
    w.path_row = r;
    w.speed_mps = o.speed_mps;
    m.waypoints.push_back(w);
  }
  if (hover_replaces_end) m.waypoints.push_back(make.hover_above_home(path.back().pose, n - 1));
  for (int v = 0; v < static_cast<int>(plan.viewpoints.size()); ++v)
    if (!visited.count(v)) m.viewpoints_not_on_path.push_back(v);
  m.areas = mission_areas(plan.airspace, georef, m.home_m);
  m.ceiling_height_m = plan.airspace.ceiling_m;
  return m;
}

std::vector<std::string> photos_beyond_gimbal(const Mission& m, double min_deg, double max_deg) {
  std::vector<std::string> out;
  for (const auto& w : m.waypoints) {
    if (w.photo < 0 || (w.gimbal_pitch_deg >= min_deg - kGimbalSlackDeg && w.gimbal_pitch_deg <= max_deg + kGimbalSlackDeg))
      continue;
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << (w.viewpoint >= 0 ? "viewpoint " + std::to_string(w.viewpoint) : "photo " + std::to_string(w.photo)) << " ("
      << w.gimbal_pitch_deg << " deg)";
    out.push_back(s.str());
  }
  return out;
}

}  // namespace fcplan::io
