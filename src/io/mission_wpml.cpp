// DJI WPML writer (see wpml.hpp for the format's source and the flight it describes).
#include "fcplan/io/mission/wpml.hpp"

#include <algorithm>
#include <cmath>

#include "fcplan/io/zip_archive.hpp"
#include "xml_writer.hpp"

namespace fcplan::io {
namespace {

using detail::num;
using detail::XmlWriter;

constexpr const char* kStop = "toPointAndStopWithDiscontinuityCurvature";
constexpr const char* kPass = "toPointAndPassWithContinuityCurvature";

// The waypoints DJI flies: the top of the climb above home, then the mission's waypoints.
std::vector<MissionWaypoint> dji_waypoints(const Mission& m) {
  std::vector<MissionWaypoint> out;
  MissionWaypoint climb;
  climb.role = WaypointRole::start;
  climb.geo = m.takeoff_top;
  climb.local_m = m.takeoff_top_m;
  climb.height_m = m.takeoff_height_m;
  climb.speed_mps = m.speed_mps;
  if (!m.waypoints.empty()) {
    climb.heading_deg = m.waypoints.front().heading_deg;
    climb.gimbal_command_deg = m.waypoints.front().gimbal_command_deg;
  }
  out.push_back(climb);
  out.insert(out.end(), m.waypoints.begin(), m.waypoints.end());
  return out;
}

// Follow mode flies through every waypoint but the two ends, turning within its corner radius
// ("Turns before waypoint. Flies through.": toPointAndPassWithContinuityCurvature with
// useStraightLine 1 and the turn damping distance, DJI WPML common elements).
bool passes(const Mission& m, std::size_t index, std::size_t count) {
  return m.mode == FlightMode::trajectory && index > 0 && index + 1 < count;
}

void mission_config(XmlWriter& x, const Mission& m, const WpmlOptions& o, bool is_template) {
  x.open("wpml:missionConfig");
  x.leaf("wpml:flyToWaylineMode", "safely");
  x.leaf("wpml:finishAction", m.ends_at_home ? "autoLand" : "noAction");
  x.leaf("wpml:exitOnRCLost", "executeLostAction");
  x.leaf("wpml:executeRCLostAction", "hover");
  x.leaf("wpml:takeOffSecurityHeight", num(std::max(2.0, m.takeoff_height_m), 2));  // documented [2, 1500]
  if (is_template)
    x.leaf("wpml:takeOffRefPoint", num(m.home.lat_deg, 10) + "," + num(m.home.lon_deg, 10) + "," + num(m.home.height_m, 3));
  x.leaf("wpml:globalTransitionalSpeed", num(m.speed_mps, 2));
  x.open("wpml:droneInfo");
  x.leaf("wpml:droneEnumValue", o.drone_enum);
  x.leaf("wpml:droneSubEnumValue", o.drone_sub_enum);
  x.close();
  x.open("wpml:payloadInfo");
  x.leaf("wpml:payloadEnumValue", o.payload_enum);
  x.leaf("wpml:payloadPositionIndex", o.payload_position);
  x.close();
  x.close();
}

void heading_param(XmlWriter& x, const std::string& tag, double heading_deg) {
  x.open(tag);
  x.leaf("wpml:waypointHeadingMode", "smoothTransition");
  x.leaf("wpml:waypointHeadingAngle", dji_heading_deg(heading_deg));
  x.leaf("wpml:waypointHeadingPathMode", "followBadArc");  // the shorter way round
  x.close();
}

// An action group of waypoints [start, end], its actions to follow (close it after them); the
// trigger's parameter when it has one (multipleTiming: s).
void open_action_group(XmlWriter& x, int group_id, int start, int end, const char* trigger, double param = -1.0) {
  x.open("wpml:actionGroup");
  x.leaf("wpml:actionGroupId", group_id);
  x.leaf("wpml:actionGroupStartIndex", start);
  x.leaf("wpml:actionGroupEndIndex", end);
  x.leaf("wpml:actionGroupMode", "sequence");
  x.open("wpml:actionTrigger");
  x.leaf("wpml:actionTriggerType", trigger);
  if (param > 0.0) x.leaf("wpml:actionTriggerParam", num(param, 6));
  x.close();
}

void take_photo(XmlWriter& x, const MissionWaypoint& w, int action_id, const WpmlOptions& o) {
  x.open("wpml:action");
  x.leaf("wpml:actionId", action_id);
  x.leaf("wpml:actionActuatorFunc", "takePhoto");
  x.open("wpml:actionActuatorFuncParam");
  x.leaf("wpml:fileSuffix", w.viewpoint >= 0 ? "vp" + std::to_string(w.viewpoint) : "photo" + std::to_string(w.photo));
  x.leaf("wpml:payloadPositionIndex", o.payload_position);
  x.close();
  x.close();
}

// Follow mode: the photo on arrival, flying through.
void photo_on_the_fly(XmlWriter& x, const MissionWaypoint& w, int index, int group_id, const WpmlOptions& o) {
  open_action_group(x, group_id, index, index, "reachPoint");
  take_photo(x, w, 0, o);
  x.close();
}

// Follow mode: a run of photos, one every `interval_s` from waypoint `index` to `end` (the next
// photo waypoint), the camera's own (multipleTiming: "interval time in s").
void photo_run(XmlWriter& x, const MissionWaypoint& w, int index, int end, int group_id, const WpmlOptions& o) {
  open_action_group(x, group_id, index, end, "multipleTiming", w.run_interval_s);
  take_photo(x, w, 0, o);
  x.close();
}

// Follow mode: the gimbal turns evenly to the next waypoint's pitch along the leg from `index`.
void gimbal_along_leg(XmlWriter& x, double pitch_deg, int index, int group_id, const WpmlOptions& o) {
  open_action_group(x, group_id, index, index + 1, "betweenAdjacentPoints");
  x.open("wpml:action");
  x.leaf("wpml:actionId", 0);
  x.leaf("wpml:actionActuatorFunc", "gimbalEvenlyRotate");
  x.open("wpml:actionActuatorFuncParam");
  x.leaf("wpml:gimbalPitchRotateAngle", num(pitch_deg, 2));
  x.leaf("wpml:payloadPositionIndex", o.payload_position);
  x.close();
  x.close();
  x.close();
}

// Path mode, on arrival at a viewpoint: turn the gimbal to the planned pitch, then take the photo.
void photo_actions(XmlWriter& x, const MissionWaypoint& w, int index, int group_id, const WpmlOptions& o) {
  open_action_group(x, group_id, index, index, "reachPoint");
  x.open("wpml:action");
  x.leaf("wpml:actionId", 0);
  x.leaf("wpml:actionActuatorFunc", "gimbalRotate");
  x.open("wpml:actionActuatorFuncParam");
  x.leaf("wpml:gimbalHeadingYawBase", "north");
  x.leaf("wpml:gimbalRotateMode", "absoluteAngle");
  x.leaf("wpml:gimbalPitchRotateEnable", 1);
  x.leaf("wpml:gimbalPitchRotateAngle", num(w.gimbal_command_deg, 2));
  x.leaf("wpml:gimbalRollRotateEnable", 0);
  x.leaf("wpml:gimbalRollRotateAngle", 0);
  x.leaf("wpml:gimbalYawRotateEnable", 0);  // the aircraft's heading aims the camera
  x.leaf("wpml:gimbalYawRotateAngle", 0);
  x.leaf("wpml:gimbalRotateTimeEnable", 0);
  x.leaf("wpml:gimbalRotateTime", 0);
  x.leaf("wpml:payloadPositionIndex", o.payload_position);
  x.close();
  x.close();
  take_photo(x, w, 1, o);
  x.close();
}

void turn_param(XmlWriter& x, bool pass, double damping_m) {
  x.open("wpml:waypointTurnParam");
  x.leaf("wpml:waypointTurnMode", pass ? kPass : kStop);
  x.leaf("wpml:waypointTurnDampingDist", pass ? num(damping_m, 2) : "0");
  x.close();
}

void placemark(XmlWriter& x, const Mission& m, const std::vector<MissionWaypoint>& wps, std::size_t i, int& group_id,
               const WpmlOptions& o, bool is_template) {
  const MissionWaypoint& w = wps[i];
  const int index = static_cast<int>(i);
  const bool follow = m.mode == FlightMode::trajectory;
  const bool pass = passes(m, i, wps.size());
  const double speed = follow ? std::max(w.speed_mps, 0.1) : m.speed_mps;  // documented (0, max]
  x.open("Placemark");
  x.open("Point");
  x.leaf("coordinates", num(w.geo.lon_deg, 10) + "," + num(w.geo.lat_deg, 10));
  x.close();
  x.leaf("wpml:index", index);
  if (is_template) {
    x.leaf("wpml:ellipsoidHeight", num(w.geo.height_m, 3));
    x.leaf("wpml:height", num(w.height_m, 3));
    x.leaf("wpml:useGlobalHeight", 0);
    x.leaf("wpml:useGlobalSpeed", follow ? 0 : 1);
    if (follow) x.leaf("wpml:waypointSpeed", num(speed, 2));
    x.leaf("wpml:useGlobalHeadingParam", 0);
    heading_param(x, "wpml:waypointHeadingParam", w.heading_deg);
    x.leaf("wpml:useGlobalTurnParam", follow ? 0 : 1);
    if (follow) {
      turn_param(x, pass, w.corner_radius_m);
      x.leaf("wpml:useStraightLine", 1);
    }
    x.leaf("wpml:gimbalPitchAngle", num(w.gimbal_command_deg, 2));
  } else {
    x.leaf("wpml:executeHeight", num(w.height_m, 3));
    x.leaf("wpml:waypointSpeed", num(speed, 2));
    heading_param(x, "wpml:waypointHeadingParam", w.heading_deg);
    turn_param(x, pass, w.corner_radius_m);
    if (follow) x.leaf("wpml:useStraightLine", 1);
  }
  if (w.photo >= 0) {
    if (follow) photo_on_the_fly(x, w, index, group_id++, o);
    else photo_actions(x, w, index, group_id++, o);
  }
  if (follow && w.run_count > 0) {
    std::size_t end = i + 1;
    while (end + 1 < wps.size() && wps[end].photo < 0) ++end;
    photo_run(x, w, index, static_cast<int>(end), group_id++, o);
  }
  if (follow && i + 1 < wps.size() && std::abs(wps[i + 1].gimbal_command_deg - w.gimbal_command_deg) > 0.005)
    gimbal_along_leg(x, wps[i + 1].gimbal_command_deg, index, group_id++, o);
  x.close();
}

std::string document(const Mission& m, const WpmlOptions& o, bool is_template) {
  XmlWriter x;
  x.open("kml", std::string("xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:wpml=\"") + kWpmlNamespace + "\"");
  x.open("Document");
  if (is_template) x.leaf("wpml:author", "fcplan");
  mission_config(x, m, o, is_template);
  x.open("Folder");
  if (is_template) x.leaf("wpml:templateType", "waypoint");
  x.leaf("wpml:templateId", 0);
  if (is_template) {
    x.open("wpml:waylineCoordinateSysParam");
    x.leaf("wpml:coordinateMode", "WGS84");
    x.leaf("wpml:heightMode", "relativeToStartPoint");
    x.close();
    x.leaf("wpml:autoFlightSpeed", num(m.speed_mps, 2));
    x.leaf("wpml:globalHeight", num(m.takeoff_height_m, 3));
    x.leaf("wpml:gimbalPitchMode", "usePointSetting");
    heading_param(x, "wpml:globalWaypointHeadingParam", 0.0);
    x.leaf("wpml:globalWaypointTurnMode", m.mode == FlightMode::trajectory ? kPass : kStop);
    if (m.mode == FlightMode::trajectory) x.leaf("wpml:globalUseStraightLine", 1);
  } else {
    x.leaf("wpml:executeHeightMode", "relativeToStartPoint");
    x.leaf("wpml:waylineId", 0);
    x.leaf("wpml:autoFlightSpeed", num(m.speed_mps, 2));
  }
  int group_id = 0;
  const auto wps = dji_waypoints(m);
  for (std::size_t i = 0; i < wps.size(); ++i) placemark(x, m, wps, i, group_id, o, is_template);
  return x.finish();
}

}  // namespace

int dji_heading_deg(double heading_deg) {
  int h = static_cast<int>(std::lround(std::remainder(heading_deg, 360.0)));  // [-180, 180]
  if (h < -180) h += 360;
  if (h > 180) h -= 360;
  return h;
}

WpmlFiles wpml_files(const Mission& m, const WpmlOptions& o) {
  WpmlFiles f;
  f.template_kml = document(m, o, true);
  f.waylines_wpml = document(m, o, false);
  f.waypoints = static_cast<int>(m.waypoints.size()) + 1;
  return f;
}

void write_kmz(const std::filesystem::path& path, const WpmlFiles& f) {
  write_zip(path, {{"wpmz/template.kml", f.template_kml}, {"wpmz/waylines.wpml", f.waylines_wpml}});
}

}  // namespace fcplan::io
