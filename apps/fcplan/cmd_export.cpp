// `fcplan export DIR`: mission files that flight software loads, from a plan folder.
//   qgc  -> mission.plan (QGroundControl: PX4 or ArduPilot)
//   wpml -> mission.kmz  (DJI Pilot 2 / FlightHub 2)
//   kml  -> mission.kml  (a quick look in any map viewer)
// Limit checks are printed as warnings and written to mission_check.json beside the files.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/core/angles.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/kml.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "fcplan/io/mission/wpml.hpp"
#include "fcplan/io/output_dir.hpp"

namespace fcplan::app {
namespace {
namespace fs = std::filesystem;

struct ExportFlags {
  std::string dir, origin, utm, offset, home, gimbal_range = "-90,30", autopilot = "px4", out;
  std::vector<std::string> formats;
  double heading_deg = 90.0, takeoff_height_m = 2.5, hold_s = 1.0;
  std::optional<double> speed_mps;  // not given: the plan's limits.v_max_mps
  bool force = false;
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
  const auto g = numbers(f.gimbal_range, 2, "--gimbal-pitch-range", "MIN,MAX in degrees, e.g. -90,30");
  o.gimbal_pitch_min_deg = g[0];
  o.gimbal_pitch_max_deg = g[1];
  return o;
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

// Writes one format to `out`; returns its item count (mission items, or waypoints).
int write_format(const std::string& format, const fs::path& out, const io::Mission& mission,
                 const io::PlanFolder& plan, const ExportFlags& f, io::Autopilot autopilot) {
  if (format == "qgc") {
    io::QgcOptions q;
    q.autopilot = autopilot;
    q.acceptance_radius_m = f.acceptance_radius_m;
    q.yaw_rate_dps = rad2deg(plan.yaw_rate_max_radps.value_or(LimitsConfig{}.yaw_rate_max_radps));
    const auto json = io::qgc_plan(mission, q);
    io::write_qgc_plan(out, json);
    return static_cast<int>(json["mission"]["items"].size());
  }
  if (format == "wpml") {
    io::WpmlOptions w;
    const auto d = numbers(f.dji_drone, 2, "--dji-drone", "TYPE,SUBTYPE (wpml:droneEnumValue, droneSubEnumValue)");
    w.drone_enum = static_cast<int>(d[0]);
    w.drone_sub_enum = static_cast<int>(d[1]);
    w.payload_enum = f.dji_payload;
    const auto files = io::wpml_files(mission, w);
    io::write_kmz(out, files);
    return files.waypoints;
  }
  io::KmlOptions k;
  k.absolute = f.kml_altitude == "absolute";
  io::write_kml(out, io::kml_document(mission, k));
  return static_cast<int>(mission.waypoints.size());
}

// The summary of this export, keeping the other formats' checks of an earlier export of the same
// mission (same georeference and home), so that exporting one format at a time leaves every
// format's checks on record.
std::string merged_summary(const fs::path& summary, const std::string& fresh, const std::vector<std::string>& formats) {
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return fresh;
  std::ifstream in(summary, std::ios::binary);
  const nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
  nlohmann::json now = nlohmann::json::parse(fresh);
  if (!old.is_object() || !old.contains("exports") || !old["exports"].is_array() ||
      old.value("georeference", nlohmann::json()) != now["georeference"] || old.value("home", nlohmann::json()) != now["home"])
    return fresh;
  nlohmann::json exports = nlohmann::json::array();
  for (const char* format : {"qgc", "wpml", "kml"}) {
    const bool mine = std::find(formats.begin(), formats.end(), format) != formats.end();
    for (const auto& e : mine ? now["exports"] : old["exports"])
      if (e.is_object() && e.value("format", "") == format) exports.push_back(e);
  }
  now["exports"] = exports;
  return now.dump(2) + "\n";
}

int run_export(const ExportFlags& f) {
  const auto formats = formats_of(f.formats);
  if (formats.empty()) throw InputError("--format: give qgc, wpml, kml or all");
  if (!f.out.empty() && formats.size() != 1) throw InputError("--out names one file; export one --format at a time with it");
  const io::Autopilot autopilot = io::parse_autopilot(f.autopilot);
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
  const io::Georeference georef = georeference(f, plan);
  const io::Mission mission = io::build_mission(plan, georef, mission_options(f, plan));
  spdlog::info("{} waypoints, {} viewpoints; {}", mission.waypoints.size(), plan.viewpoints.size(), mission.georeference);

  io::MissionLimits limits;
  limits.acceptance_radius_m = f.acceptance_radius_m;
  limits.max_height_m = f.max_height_m;
  limits.max_leg_m = f.max_leg_m;
  std::vector<io::MissionCheck> checks;
  std::set<std::string> printed;
  fs::path summary_dir = f.dir;
  for (const auto& format : formats) {
    const fs::path out = !f.out.empty() ? fs::path(f.out)
                         : fs::path(f.dir) / (format == "qgc" ? "mission.plan" : format == "wpml" ? "mission.kmz" : "mission.kml");
    if (!f.out.empty()) summary_dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    const int items = write_format(format, out, mission, plan, f, autopilot);
    const int max_items = f.max_items > 0 ? f.max_items : io::default_max_items(format, autopilot);
    checks.push_back(io::check_mission(mission, limits, format, items, max_items));
    report(checks.back(), printed);
    spdlog::info("wrote {} ({} {}, {} photos, {:.1f} m, heights {:.1f}..{:.1f} m above home, {} warnings)",
                 out.string(), items, format == "qgc" ? "mission items" : "waypoints", checks.back().photos,
                 checks.back().length_m, checks.back().min_height_m, checks.back().max_height_m,
                 checks.back().warnings.size());
  }
  const fs::path summary = summary_dir / "mission_check.json";
  io::write_text_file(summary, merged_summary(summary, io::check_to_json(checks, mission), formats));
  spdlog::info("limit checks in {}", summary.string());
  if (!mission.ends_at_home)
    spdlog::error("the exported mission does NOT return home and does not land (see the warning above)");
  return 0;
}

}  // namespace

void register_export(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write mission files for QGroundControl, DJI Pilot 2 or a map viewer");
  auto f = std::make_shared<ExportFlags>();
  cmd->add_option("dir", f->dir, "Plan folder (viewpoints.csv, path.csv, report.json) from `fcplan plan`")->required();
  cmd->add_option("--origin", f->origin, "Geodetic position of the local origin: LAT,LON,ALT (deg, deg, ellipsoidal m)");
  cmd->add_option("--heading", f->heading_deg, "Heading of local +x, degrees clockwise from north (90 = ENU)")->capture_default_str();
  cmd->add_option("--utm", f->utm, "The cloud was in UTM coordinates of this zone (e.g. 48N); instead of --origin");
  cmd->add_option("--offset", f->offset, "With --utm: plan + offset = UTM x,y,z (default: none if the plan is in UTM, else report.json's cloud offset)");
  cmd->add_option("--format", f->formats, "qgc, wpml, kml or all (comma-separated or repeated)")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--autopilot", f->autopilot, "QGC plan flavour: px4 or ardupilot")->capture_default_str();
  cmd->add_option("--home", f->home, "Takeoff and landing point x,y,z in the plan frame (default: the start, path row 0)");
  cmd->add_option("--gimbal-pitch-range", f->gimbal_range, "The gimbal's pitch range MIN,MAX in degrees")->capture_default_str();
  cmd->add_option("--out", f->out, "Output file (one format only; default DIR/mission.plan|kmz|kml)");
  cmd->add_option("--speed", f->speed_mps, "Cruise speed m/s (default: limits.v_max_mps from report.json)");
  cmd->add_flag("--force", f->force, "Export a rejected plan (one whose report.json lists violations) anyway");
  cmd->add_option("--takeoff-height", f->takeoff_height_m, "Vertical climb above home before the first leg, m")->capture_default_str();
  cmd->add_option("--hold", f->hold_s, "Hover at each viewpoint before the photo, s")->capture_default_str();
  cmd->add_option("--max-items", f->max_items, "Mission items the controller accepts (default: PX4 500, ArduPilot 700)");
  cmd->add_option("--acceptance-radius", f->acceptance_radius_m, "Waypoint acceptance radius of the controller, m")->capture_default_str();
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
