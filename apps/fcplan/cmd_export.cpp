// `fcplan export DIR`: mission files that flight software loads, from a plan folder.
//   qgc  -> mission.plan (QGroundControl: PX4 or ArduPilot; mission-partN.plan when split)
//   wpml -> mission.kmz  (DJI Pilot 2 / FlightHub 2)
//   kml  -> mission.kml  (a quick look in any map viewer)
// and setpoints.csv (the trajectory for offboard flight). `--follow trajectory` (the default)
// flies the optimised trajectory without stopping; `--follow path` the stop-and-go path. Limit
// checks and the flight-time estimate are printed and written to mission_check.json.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "app.hpp"
#include "commands.hpp"
#include "export_clearance.hpp"
#include "fcplan/core/angles.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/checks.hpp"
#include "fcplan/io/mission/kml.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "fcplan/io/mission/setpoints.hpp"
#include "fcplan/io/mission/wpml.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/io/sortie_files.hpp"

namespace fcplan::app {
namespace {
namespace fs = std::filesystem;

struct ExportFlags {
  std::string dir, origin, utm, offset, home, gimbal_range, autopilot = "px4", out, follow, cloud, photos = "all";
  std::vector<std::string> formats;
  double heading_deg = 90.0, takeoff_height_m = 2.5, hold_s = 1.0, follow_tolerance_m = 0.2, photo_radius_m = 1.0;
  double aim_tolerance_deg = mission::kDefaultAimToleranceDeg;
  std::optional<double> speed_mps;  // not given: the plan's limits.v_max_mps
  bool force = false, no_setpoints = false;
  double acceptance_radius_m = 2.0, max_height_m = 120.0, max_leg_m = 1000.0;
  int max_items = 0;
  std::string kml_altitude = "relative", dji_drone = "67,0";
  int dji_payload = 52;
};

// "a,b,c" -> n numbers; the flag's name and the expected shape in the message.
std::vector<double> numbers(const std::string& text, std::size_t n, const std::string& flag, const std::string& shape) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string cell;
  while (std::getline(s, cell, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(cell, &used));
      if (used != cell.size() || !std::isfinite(out.back())) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      throw InputError(flag + " \"" + text + "\": \"" + cell + "\" is not a number; expected " + shape);
    }
  }
  if (out.size() != n) throw InputError(flag + " \"" + text + "\": expected " + shape);
  return out;
}

Vec3 vec3(const std::string& text, const std::string& flag) {
  const auto v = numbers(text, 3, flag, "x,y,z in metres");
  return Vec3(v[0], v[1], v[2]);
}

io::Georeference georeference(const ExportFlags& f, const io::PlanFolder& plan) {
  if (f.origin.empty() == f.utm.empty())
    throw InputError("give exactly one of --origin LAT,LON,ALT (a local frame) or --utm ZONE (a cloud in UTM)");
  if (!f.origin.empty()) {
    const auto v = numbers(f.origin, 3, "--origin", "LAT,LON,ALT (degrees, degrees, ellipsoidal metres)");
    // A local frame is metres from the origin; a plan of a georeferenced cloud (UTM, say) is in
    // its input frame, hundreds of km away, and would be placed near a pole without a word.
    double reach = 0.0;
    for (const auto& w : plan.path) reach = std::max(reach, w.pose.position.head<2>().norm());
    for (const auto& vp : plan.viewpoints) reach = std::max(reach, vp.pose.position.head<2>().norm());
    constexpr double kLocalReach = 50000.0;
    if (reach > kLocalReach) {
      std::ostringstream m;
      m << f.dir << ": the plan's coordinates reach " << std::fixed << std::setprecision(0) << reach / 1000.0
        << " km from the origin of the local frame that --origin places";
      if (plan.cloud_offset_m && plan.cloud_offset_m->head<2>().norm() > kLocalReach)
        m << " (report.json: the cloud was offset by " << std::setprecision(1) << plan.cloud_offset_m->x() << ", "
          << plan.cloud_offset_m->y() << ", " << plan.cloud_offset_m->z() << " m, a projected frame such as UTM)";
      m << "; give --utm ZONE for a cloud in UTM coordinates, or plan a cloud in local metres";
      throw InputError(m.str());
    }
    return io::Georeference::local_tangent({v[0], v[1], v[2]}, f.heading_deg);
  }
  // Plan files may be in the recentred local frame (local + cloud offset = UTM) or already in the
  // cloud's input frame (UTM): an explicit --offset wins, then what the coordinates look like.
  Vec3 offset = Vec3::Zero();
  if (!f.offset.empty())
    offset = vec3(f.offset, "--offset");
  else if (io::plan_in_utm_coordinates(plan))
    spdlog::info("--utm: the plan's coordinates are UTM already (input frame); no offset added");
  else if (plan.cloud_offset_m)
    offset = *plan.cloud_offset_m;
  else
    spdlog::warn("--utm: the plan's coordinates are not UTM-sized and report.json has no cloud offset "
                 "(cloud.offset_m); give --offset x,y,z, taking 0");
  return io::Georeference::utm(io::parse_utm_zone(f.utm), offset);
}

io::MissionOptions mission_options(const ExportFlags& f, const io::PlanFolder& plan) {
  io::MissionOptions o;
  if (!f.home.empty()) o.home_m = vec3(f.home, "--home");
  o.has_ground = plan.has_ground.value_or(false);
  o.ground_z_m = plan.ground_z_m.value_or(0.0);
  if (f.speed_mps) {
    const double speed = *f.speed_mps;
    if (!(speed > 0.0) || !std::isfinite(speed))
      throw InputError("--speed " + (std::ostringstream() << speed).str() + ": the cruise speed must be a number above 0 m/s");
    o.speed_mps = speed;
    if (plan.v_max_mps && speed > *plan.v_max_mps + 1e-9)
      spdlog::warn("--speed {} m/s is above the {} m/s (limits.v_max_mps) the plan was checked at", speed,
                   *plan.v_max_mps);
  } else if (plan.v_max_mps)
    o.speed_mps = *plan.v_max_mps;
  else {
    o.speed_mps = LimitsConfig{}.v_max_mps;
    spdlog::info("speed: no limits.v_max_mps in report.json, using the default {} m/s (set --speed)", o.speed_mps);
  }
  o.takeoff_height_m = f.takeoff_height_m;
  o.photo_hold_s = f.hold_s;
  // The gimbal: by default the range the plan was planned for, so that nothing is clamped.
  if (!f.gimbal_range.empty()) {
    const auto g = numbers(f.gimbal_range, 2, "--gimbal-pitch-range", "MIN,MAX in degrees, e.g. -90,30");
    o.gimbal_pitch_min_deg = g[0];
    o.gimbal_pitch_max_deg = g[1];
  } else {
    const CameraConfig camera;
    o.gimbal_pitch_min_deg = plan.camera_pitch_min_deg.value_or(camera.pitch_min());
    o.gimbal_pitch_max_deg = plan.camera_pitch_max_deg.value_or(camera.pitch_max());
    if (!plan.camera_pitch_min_deg || !plan.camera_pitch_max_deg)
      spdlog::info("gimbal: report.json names no camera pitch range; taking {}..{} deg (set --gimbal-pitch-range)",
                   o.gimbal_pitch_min_deg, o.gimbal_pitch_max_deg);
  }
  return o;
}

mission::VehicleLimits vehicle_limits(const io::PlanFolder& plan, const io::MissionOptions& o) {
  const LimitsConfig d;
  mission::VehicleLimits l;
  l.v_max_mps = o.speed_mps;
  l.a_max_mps2 = plan.a_max_mps2.value_or(d.a_max_mps2);
  l.j_max_mps3 = plan.j_max_mps3.value_or(d.j_max_mps3);
  l.yaw_rate_max_radps = plan.yaw_rate_max_radps.value_or(d.yaw_rate_max_radps);
  l.pitch_rate_max_radps = plan.pitch_rate_max_radps.value_or(d.pitch_rate_max_radps);
  l.vertical_speed_mps = o.speed_mps;
  return l;
}

// A gimbal narrower than the photos need is refused, as a rejected plan is, unless --force.
void check_gimbal(const ExportFlags& f, const io::Mission& mission) {
  if (f.gimbal_range.empty()) return;
  const auto beyond = io::photos_beyond_gimbal(mission, mission.gimbal_pitch_min_deg, mission.gimbal_pitch_max_deg);
  if (beyond.empty()) return;
  std::string listed;
  for (std::size_t k = 0; k < beyond.size() && k < 8; ++k) listed += (k ? ", " : "") + beyond[k];
  if (beyond.size() > 8) listed += ", ...";
  const std::string what = "--gimbal-pitch-range " + f.gimbal_range + " cannot take " + std::to_string(beyond.size()) +
                           " of the " + std::to_string(mission.photos.size()) + " photos as planned: " + listed;
  if (!f.force)
    throw InputError(what + ". Re-plan with camera.pitch_min_deg/pitch_max_deg set to the gimbal's range, or give "
                     "--force to export them clamped");
  spdlog::warn("--force: {}; exported clamped", what);
}

// Prints a check's warnings, each text once per run (--format all checks the same waypoints
// three times; only the format-specific ones differ).
void report(const io::MissionCheck& c, std::set<std::string>& printed) {
  for (const auto& w : c.warnings) {
    if (!printed.insert(w.code + ": " + w.message).second) continue;
    if (w.code == "no_return")
      spdlog::error("{}", w.message);  // loud: the mission will not bring the drone back
    else
      spdlog::warn("{}: {}", w.code, w.message);
  }
}

// Every requested format, "qgc,kml" and repeated flags alike, in a fixed order.
std::vector<std::string> formats_of(const std::vector<std::string>& given) {
  std::vector<std::string> wanted;
  for (const auto& g : given) {
    std::stringstream s(g);
    std::string f;
    while (std::getline(s, f, ',')) {
      if (f == "all") {
        wanted.insert(wanted.end(), {"qgc", "wpml", "kml"});
        continue;
      }
      if (f != "qgc" && f != "wpml" && f != "kml") throw InputError("--format \"" + f + "\": expected qgc, wpml, kml or all");
      wanted.push_back(f);
    }
  }
  std::vector<std::string> out;
  for (const char* f : {"qgc", "wpml", "kml"})
    if (std::find(wanted.begin(), wanted.end(), f) != wanted.end()) out.push_back(f);
  return out;
}

// mission.plan, or mission-part1.plan, mission-part2.plan, ... for a split mission.
fs::path part_path(const fs::path& file, std::size_t part, std::size_t parts) {
  if (parts == 1) return file;
  return file.parent_path() / (file.stem().string() + "-part" + std::to_string(part + 1) + file.extension().string());
}

// Parts of an earlier export of this file that this one does not write again.
void remove_stale_parts(const fs::path& file, std::size_t parts) {
  std::error_code ec;
  if (parts > 1) fs::remove(file, ec);
  for (std::size_t k = parts == 1 ? 0 : parts; k < 1000; ++k) {
    if (!fs::remove(part_path(file, k, 2), ec)) break;
  }
}

struct Written {
  int items = 0;                // mission items (QGC) or waypoints
  std::vector<int> part_items;  // per file when split
  std::string files;
};

Written write_format(const std::string& format, const fs::path& out, const io::Mission& mission,
                     const io::PlanFolder& plan, const ExportFlags& f, const io::MissionLimits& limits, int max_items) {
  const io::Autopilot autopilot = limits.autopilot;
  Written w;
  w.files = out.string();
  if (format == "qgc") {
    io::QgcOptions q;
    q.autopilot = autopilot;
    q.acceptance_radius_m = f.acceptance_radius_m;
    q.yaw_rate_dps = rad2deg(plan.yaw_rate_max_radps.value_or(LimitsConfig{}.yaw_rate_max_radps));
    q.max_items = max_items;
    if (autopilot == io::Autopilot::ardupilot && mission.mode == io::FlightMode::trajectory) {
      q.stop_at = io::ardupilot_radius(mission, limits.vehicle).stop;
      q.stop_hold_s = io::kArduPilotStopHoldS;
    }
    const auto plans = io::qgc_plans(mission, q);
    remove_stale_parts(out, plans.size());
    w.files.clear();
    for (std::size_t k = 0; k < plans.size(); ++k) {
      const fs::path file = part_path(out, k, plans.size());
      io::write_qgc_plan(file, plans[k]);
      const int n = static_cast<int>(plans[k]["mission"]["items"].size());
      w.items += n;
      if (plans.size() > 1) w.part_items.push_back(n);
      w.files += (k ? ", " : "") + file.string();
    }
    return w;
  }
  if (format == "wpml") {
    io::WpmlOptions o;
    const auto d = numbers(f.dji_drone, 2, "--dji-drone", "TYPE,SUBTYPE (wpml:droneEnumValue, droneSubEnumValue)");
    o.drone_enum = static_cast<int>(d[0]);
    o.drone_sub_enum = static_cast<int>(d[1]);
    o.payload_enum = f.dji_payload;
    const auto files = io::wpml_files(mission, o);
    io::write_kmz(out, files);
    w.items = files.waypoints;
    return w;
  }
  io::KmlOptions k;
  k.absolute = f.kml_altitude == "absolute";
  io::write_kml(out, io::kml_document(mission, k));
  w.items = static_cast<int>(mission.waypoints.size());
  return w;
}

// The summary of this export, keeping the other formats' checks of an earlier export of the same
// mission (same georeference, home and mode), so that exporting one format at a time leaves every
// format's checks on record.
std::string merged_summary(const fs::path& summary, const std::string& fresh, const std::vector<std::string>& formats) {
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return fresh;
  std::ifstream in(summary, std::ios::binary);
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  nlohmann::json now = nlohmann::json::parse(fresh);
  if (!old.is_object() || !old.contains("exports") || !old["exports"].is_array())
    return fresh;
  for (const char* key : {"georeference", "home", "mode", "photos_from"})
    if (old.value(key, nlohmann::json()) != now[key]) return fresh;
  nlohmann::json exports = nlohmann::json::array();
  for (const char* format : {"qgc", "wpml", "kml"}) {
    const bool mine = std::find(formats.begin(), formats.end(), format) != formats.end();
    for (const auto& e : mine ? now["exports"] : old["exports"])
      if (e.is_object() && e.value("format", "") == format) exports.push_back(e);
  }
  now["exports"] = exports;
  return now.dump(2) + "\n";
}

// --follow: as given; by default the trajectory when the plan folder has one, else the path.
io::FlightMode flight_mode(const ExportFlags& f, const io::PlanFolder& plan) {
  if (!f.follow.empty()) return io::parse_flight_mode(f.follow);
  if (plan.trajectory) return io::FlightMode::trajectory;
  spdlog::warn("the plan folder has no trajectory_pieces.json: exporting the stop-and-go path (--follow path); "
               "re-plan with `fcplan plan` to fly the optimised trajectory");
  return io::FlightMode::path;
}

io::Mission build(const ExportFlags& f, const io::PlanFolder& plan, const io::Georeference& georef,
                  const io::MissionOptions& options) {
  if (flight_mode(f, plan) == io::FlightMode::path) return io::build_mission(plan, georef, options);
  std::string photos_from;
  const std::vector<mission::Photo> photos = io::follow_photos(plan, photos_from, f.photos == "viewpoints");
  const std::unique_ptr<Clearance> clearance = plan_clearance(f.dir, f.cloud, plan);
  mission::FollowConfig config;
  config.tolerance_m = f.follow_tolerance_m;
  config.max_speed_mps = plan.v_max_mps.value_or(LimitsConfig{}.v_max_mps);
  config.max_corner_radius_m = f.acceptance_radius_m;
  config.photo_corner_radius_m = std::min(f.photo_radius_m, f.acceptance_radius_m);
  config.min_corner_radius_m = std::min(config.min_corner_radius_m, config.photo_corner_radius_m);
  Trajectory trajectory = *plan.trajectory;
  trajectory.set_pitch_range(std::max(trajectory.pitch_min_rad(), deg2rad(options.gimbal_pitch_min_deg)),
                             std::min(trajectory.pitch_max_rad(), deg2rad(options.gimbal_pitch_max_deg)));
  // Photos evenly spaced between two waypoint photos are the camera's own (a run), not waypoints;
  // a run's photo whose aim the even turn between the waypoints around it misses gets a waypoint
  // that aims there (and takes no photo).
  mission::PhotoTriggers triggers;
  const mission::FollowPath path =
      mission::follow_with_camera_runs(trajectory, photos, clearance->legs(), config, f.aim_tolerance_deg, triggers);
  spdlog::info("following the trajectory: {} waypoints within {:.2f} m of it (tolerance {} m), legs at least {:.2f} m "
               "from the cloud; {} photos at {}, {} of them at waypoints and {} taken by the camera's interval runs",
               path.waypoints.size(), path.max_deviation_m, f.follow_tolerance_m, path.min_leg_clearance_m,
               photos.size(), photos_from == "photos.csv" ? "the rows of photos.csv" : "the viewpoints",
               triggers.anchors.size(), triggers.triggered());
  if (path.forced_legs > 0)
    spdlog::warn("leg_clearance: {} stretches of a few centimetres fail the leg test where the trajectory itself runs; "
                 "kept as the trajectory flies them", path.forced_legs);
  return io::build_follow_mission(plan, path, photos, photos_from, georef, options, &triggers);
}

// One flight's mission files in DIR: mission<suffix>.plan|kmz|kml, setpoints<suffix>.csv and
// mission_check<suffix>.json (suffix "" for a single flight, "_NN" for sortie NN). Returns the
// longest of the formats' estimated flights, takeoff and landing included.
double export_flight(const ExportFlags& f, const io::PlanFolder& plan, const std::string& suffix) {
  double longest_s = 0.0;
  const auto formats = formats_of(f.formats);
  const io::Georeference georef = georeference(f, plan);
  const io::MissionOptions options = mission_options(f, plan);
  io::Mission mission = build(f, plan, georef, options);
  io::drop_idle_speed_changes(mission, vehicle_limits(plan, options));
  check_gimbal(f, mission);
  spdlog::info("{} waypoints, {} photos; home is {} ({:.2f} m below the start); {}", mission.waypoints.size(),
               mission.photos.size(), mission.home_from, mission.start_m.z() - mission.home_m.z(), mission.georeference);

  io::MissionLimits limits;
  limits.acceptance_radius_m = f.acceptance_radius_m;
  limits.max_height_m = f.max_height_m;
  limits.max_leg_m = f.max_leg_m;
  limits.autopilot = io::parse_autopilot(f.autopilot);
  limits.vehicle = vehicle_limits(plan, options);
  std::vector<io::MissionCheck> checks;
  std::set<std::string> printed;
  fs::path summary_dir = f.dir;
  for (const auto& format : formats) {
    const fs::path out = !f.out.empty() ? fs::path(f.out)
                         : fs::path(f.dir) / ("mission" + suffix + (format == "qgc" ? ".plan" : format == "wpml" ? ".kmz" : ".kml"));
    if (!f.out.empty()) summary_dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    const int max_items = f.max_items > 0 ? f.max_items : io::default_max_items(format, limits.autopilot);
    const Written w = write_format(format, out, mission, plan, f, limits, max_items);
    checks.push_back(io::check_mission(mission, limits, format, w.items, max_items, w.part_items));
    const io::MissionCheck& c = checks.back();
    longest_s = std::max(longest_s, c.estimate.total_s());
    report(c, printed);
    spdlog::info("wrote {} ({} {}, {} photos, {:.1f} m, heights {:.1f}..{:.1f} m above home, {} warnings)", w.files,
                 w.items, format == "qgc" ? "mission items" : "waypoints", c.photos, c.length_m, c.min_height_m,
                 c.max_height_m, c.warnings.size());
    spdlog::info("  estimated flight {:.0f} s ({:.0f} s without takeoff and landing; the trajectory takes {})",
                 c.estimate.total_s(), c.estimate.without_takeoff_landing_s(),
                 mission.trajectory_time_s ? fmt::format("{:.0f} s", *mission.trajectory_time_s) : "?");
    for (const auto& s : c.controller_settings) spdlog::info("  set {}", s);
  }
  if (plan.trajectory && !f.no_setpoints) {
    Trajectory trajectory = *plan.trajectory;
    trajectory.set_pitch_range(std::max(trajectory.pitch_min_rad(), deg2rad(options.gimbal_pitch_min_deg)),
                               std::min(trajectory.pitch_max_rad(), deg2rad(options.gimbal_pitch_max_deg)));
    const fs::path setpoints = summary_dir / ("setpoints" + suffix + ".csv");
    const int rows = io::write_setpoints_csv(setpoints, trajectory, georef, mission.home);
    spdlog::info("wrote {} ({} setpoints at 20 Hz, plan frame and NED at home, for offboard flight)", setpoints.string(), rows);
  }
  const fs::path summary = summary_dir / ("mission_check" + suffix + ".json");
  io::write_text_file(summary, merged_summary(summary, io::check_to_json(checks, mission), formats));
  spdlog::info("limit checks and estimates in {}", summary.string());
  if (!mission.ends_at_home)
    spdlog::error("the exported mission does NOT return home and does not land (see the warning above)");
  return longest_s;
}

int run_export(const ExportFlags& f) {
  const auto formats = formats_of(f.formats);
  if (formats.empty()) throw InputError("--format: give qgc, wpml, kml or all");
  if (!f.out.empty() && formats.size() != 1) throw InputError("--out names one file; export one --format at a time with it");
  io::parse_autopilot(f.autopilot);
  if (!f.follow.empty()) io::parse_flight_mode(f.follow);
  if (!(f.follow_tolerance_m > 0.0)) throw InputError("--follow-tolerance must be > 0 m");
  if (!(f.aim_tolerance_deg > 0.0)) throw InputError("--aim-tolerance must be > 0 deg");
  if (!(f.acceptance_radius_m > 0.0)) throw InputError("--acceptance-radius must be > 0 m");
  if (!(f.photo_radius_m > 0.0)) throw InputError("--photo-radius must be > 0 m");
  if (f.kml_altitude != "relative" && f.kml_altitude != "absolute")
    throw InputError("--kml-altitude \"" + f.kml_altitude + "\": expected relative or absolute");

  const io::PlanFolder plan = io::read_plan_folder(f.dir);
  if (!plan.violations.empty()) {
    std::string listed;
    for (std::size_t k = 0; k < plan.violations.size() && k < 3; ++k) listed += (k ? "; " : "") + plan.violations[k];
    if (!f.force)
      throw InputError(f.dir + ": a rejected plan (report.json lists " + std::to_string(plan.violations.size()) +
                       " violation(s): " + listed + "); its flight breaks the limits it was checked against. Re-plan "
                       "(e.g. other limits or preset), or give --force to export it anyway");
    spdlog::warn("--force: exporting a rejected plan: {}", listed);
  }
  // A plan of several sorties (issue 22): one mission per sortie, mission_01, mission_02, ... in the
  // order sorties.json lists them (by drone, then the order each drone flies them).
  const fs::path sorties_json = fs::path(f.dir) / "sorties.json";
  if (!plan.trajectory && fs::exists(sorties_json)) {
    if (!f.out.empty()) throw InputError("--out names one file; a plan of sorties writes mission_NN files into " + f.dir);
    std::ifstream in(sorties_json);
    const nlohmann::json sj = nlohmann::json::parse(in, nullptr, false);
    if (sj.is_discarded() || !sj.contains("sorties") || !sj["sorties"].is_array())
      throw InputError(sorties_json.string() + ": not the sorties.json `fcplan plan` writes; re-plan");
    for (const auto& s : sj["sorties"]) {
      const std::string nn = io::sortie_dir_name(s.value("id", 0));
      spdlog::info("sortie {} (drone {}, take-off at {:.1f} s)", nn, s.value("drone", 0), s.value("start_s", 0.0));
      const double estimate_s = export_flight(f, io::read_sortie(plan, fs::path(f.dir) / "sorties" / nn), "_" + nn);
      // The planner holds each sortie's mission, as exported with the defaults, within the budget;
      // other settings (a smaller --acceptance-radius, --follow path) can make it longer.
      if (const double budget = sj.value("flight_budget_s", 0.0); budget > 0.0 && estimate_s > budget)
        spdlog::warn("sortie {}: its mission is estimated at {:.0f} s, over mission.flight_budget_s = {:.0f} s (its "
                     "trajectory takes {:.0f} s): keep the battery's reserve for it, fly the trajectory offboard "
                     "(setpoints_{}.csv), or re-plan with a smaller budget",
                     nn, estimate_s, budget, s.value("duration_s", 0.0), nn);
    }
    return 0;
  }
  export_flight(f, plan, "");
  return 0;
}

}  // namespace

void register_export(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write mission files for QGroundControl, DJI Pilot 2 or a map viewer");
  auto f = std::make_shared<ExportFlags>();
  cmd->add_option("dir", f->dir, "Plan folder (viewpoints.csv, path.csv, report.json, trajectory_pieces.json) from `fcplan plan`")->required();
  cmd->add_option("--origin", f->origin, "Geodetic position of the local origin: LAT,LON,ALT (deg, deg, ellipsoidal m)");
  cmd->add_option("--heading", f->heading_deg, "Heading of local +x, degrees clockwise from north (90 = ENU)")->capture_default_str();
  cmd->add_option("--utm", f->utm, "The cloud was in UTM coordinates of this zone (e.g. 48N); instead of --origin");
  cmd->add_option("--offset", f->offset, "With --utm: plan + offset = UTM x,y,z (default: none if the plan is in UTM, else report.json's cloud offset)");
  cmd->add_option("--format", f->formats, "qgc, wpml, kml or all (comma-separated or repeated)")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--follow", f->follow, "trajectory: fly the optimised trajectory without stopping (the default when the plan has "
                  "trajectory_pieces.json); path: stop and go at each viewpoint");
  cmd->add_option("--follow-tolerance", f->follow_tolerance_m, "Follow mode: the waypoints' legs stay this close to the trajectory, m")->capture_default_str();
  cmd->add_option("--aim-tolerance", f->aim_tolerance_deg,
                  "Follow mode: a photo of a camera run whose pitch or heading lies further than this off the even "
                  "turn between the waypoints around it gets a waypoint that aims there, deg")
      ->capture_default_str();
  cmd->add_option("--photos", f->photos,
                  "Follow mode: all (every photo of photos.csv, the overlap photogrammetry needs) or viewpoints "
                  "(one at each viewpoint: far fewer mission items)")
      ->check(CLI::IsMember({"all", "viewpoints"}))
      ->capture_default_str();
  cmd->add_option("--photo-radius", f->photo_radius_m, "Follow mode: acceptance radius at a photo, m (the photo is taken at most this far ahead of its point)")->capture_default_str();
  cmd->add_option("--cloud", f->cloud, "Follow mode: the plan's cloud, for the legs' clearance (default: report.json's input.cloud)");
  cmd->add_option("--autopilot", f->autopilot, "QGC plan flavour: px4 or ardupilot")->capture_default_str();
  cmd->add_option("--home", f->home, "Takeoff and landing point x,y,z in the plan frame (default: the ground below the start, else the start)");
  cmd->add_option("--gimbal-pitch-range", f->gimbal_range, "The gimbal's pitch range MIN,MAX in degrees (default: the plan's camera.pitch_min_deg,pitch_max_deg)");
  cmd->add_option("--out", f->out, "Output file (one format only; default DIR/mission.plan|kmz|kml)");
  cmd->add_option("--speed", f->speed_mps, "Path mode: cruise speed m/s (default: limits.v_max_mps from report.json)");
  cmd->add_flag("--no-setpoints", f->no_setpoints, "Do not write setpoints.csv (the trajectory at 20 Hz for offboard flight)");
  cmd->add_flag("--force", f->force, "Export a rejected plan, or photos clamped to a narrower gimbal, anyway");
  cmd->add_option("--takeoff-height", f->takeoff_height_m, "Vertical climb above home when the start is at home, m")->capture_default_str();
  cmd->add_option("--hold", f->hold_s, "Path mode: hover at each viewpoint before the photo, s")->capture_default_str();
  cmd->add_option("--max-items", f->max_items, "Mission items the controller accepts (default: PX4 500, ArduPilot 700); a longer mission is split");
  cmd->add_option("--acceptance-radius", f->acceptance_radius_m, "Waypoint acceptance radius, m (follow mode: the largest one handed out)")->capture_default_str();
  cmd->add_option("--max-height", f->max_height_m, "Height ceiling above the takeoff point, m (warning)")->capture_default_str();
  cmd->add_option("--max-leg", f->max_leg_m, "Longest believable leg between waypoints, m (warning)")->capture_default_str();
  cmd->add_option("--kml-altitude", f->kml_altitude, "KML heights: relative (to ground at home) or absolute (ellipsoidal)")->capture_default_str();
  cmd->add_option("--dji-drone", f->dji_drone, "WPML droneEnumValue,droneSubEnumValue (default 67,0: M30)")->capture_default_str();
  cmd->add_option("--dji-payload", f->dji_payload, "WPML payloadEnumValue (default 52: M30 camera)")->capture_default_str();
  cmd->callback([f] {
    const int rc = guarded([&] { return run_export(*f); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
