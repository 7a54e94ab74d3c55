// Follow mode (issue 26): the ring plan's trajectory flown through, each format parsed back as the
// other software would (the QGC plan as JSON against the documented schema, WPML and KML as XML)
// and converted back to the plan frame with GeographicLib: positions within 1 cm, heights, speeds,
// gimbal pitches and photos as the mission says, every leg clear of the cloud.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/io/mission/checks.hpp"
#include "fcplan/io/mission/kml.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "fcplan/io/mission/wpml.hpp"
#include "fcplan/io/zip_archive.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using nlohmann::json;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
const auto kGeo = io::Georeference::local_tangent(test::test_origin(), 90.0);

double param(const json& item, int i) {
  const auto& v = item["params"][i];
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

struct Follow {
  io::PlanFolder plan;
  std::vector<mission::Photo> photos;
  mission::FollowPath path;
  io::Mission mission;
  std::vector<Vec3> cloud;
};

Follow follow(const std::string& name, io::MissionOptions options = {}) {
  Follow f;
  const auto dir = test::temp_dir(name);
  test::write_follow_plan(dir, test::ring_plan());
  f.plan = io::read_plan_folder(dir);
  std::string from;
  f.photos = io::follow_photos(f.plan, from);
  EXPECT_EQ(from, "viewpoints");
  f.cloud = scenes::cylinder().points;
  const KdTree tree(f.cloud);
  const mission::LegClearance clearance(&tree, nullptr, 0.3);
  f.path = mission::follow_trajectory(*f.plan.trajectory, f.photos, clearance, {});
  f.mission = io::build_follow_mission(f.plan, f.path, f.photos, from, kGeo, options);
  return f;
}

double segment_clearance(const Vec3& a, const Vec3& b, const std::vector<Vec3>& cloud) {
  double d = std::numeric_limits<double>::infinity();
  const Vec3 ab = b - a;
  for (const Vec3& p : cloud) {
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    d = std::min(d, (p - (a + t * ab)).norm());
  }
  return d;
}

// The NAV_WAYPOINT items of plans back in the plan frame.
std::vector<Vec3> qgc_waypoints(const std::vector<json>& plans, const io::Mission& m) {
  std::vector<Vec3> out;
  for (const auto& j : plans)
    for (const auto& it : j["mission"]["items"])
      if (it["command"] == io::mav::NAV_WAYPOINT)
        out.push_back(kGeo.to_local({param(it, 4), param(it, 5), m.home.height_m + param(it, 6)}));
  return out;
}

TEST(MissionFollow, PhotosAtTheViewpointsWhereTheTrajectoryPassesThem) {
  const Follow f = follow("follow-photos");
  ASSERT_EQ(f.photos.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(f.photos[k].viewpoint, static_cast<int>(k));
    EXPECT_LT((f.plan.trajectory->sample(f.photos[k].t_s).position - f.plan.viewpoints[k].pose.position).norm(), 1e-6);
  }
  EXPECT_EQ(f.mission.mode, io::FlightMode::trajectory);
  EXPECT_EQ(f.mission.photos_from, "viewpoints");
  EXPECT_TRUE(f.mission.ends_at_home);
  EXPECT_TRUE(f.mission.viewpoints_not_on_path.empty());
  int photos = 0;
  for (const auto& w : f.mission.waypoints) photos += w.photo >= 0;
  EXPECT_EQ(photos, 8);
}

TEST(MissionFollow, Px4PlanParsesBackWithinOneCentimetre) {
  const Follow f = follow("follow-px4");
  const io::Mission& m = f.mission;
  const auto plans = io::qgc_plans(m, {});
  ASSERT_EQ(plans.size(), 1u);
  const auto path = test::temp_dir("follow-px4-file") / "mission.plan";
  io::write_qgc_plan(path, plans.front());
  std::ifstream in(path);
  const json j = json::parse(in);
  const auto problems = test::validate_qgc_plan(j);
  EXPECT_TRUE(problems.empty()) << problems.front();
  const auto& items = j["mission"]["items"];
  ASSERT_EQ(items.front()["command"], io::mav::NAV_TAKEOFF);
  EXPECT_NEAR(param(items.front(), 6), 2.5, 1e-9);  // the start is home: climb the takeoff height
  EXPECT_EQ(items.back()["command"], io::mav::NAV_LAND);

  // Every waypoint: where the mission says, flown through (hold 0) with its own radius and heading.
  std::size_t w = 0;
  int photos = 0;
  double speed = std::numeric_limits<double>::quiet_NaN(), pitch = speed;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int c = items[i]["command"];
    if (c == io::mav::DO_CHANGE_SPEED) speed = param(items[i], 1);
    if (c == io::mav::DO_GIMBAL_MANAGER_PITCHYAW) pitch = param(items[i], 0);
    if (c == io::mav::IMAGE_START_CAPTURE) {
      ++photos;
      EXPECT_EQ(param(items[i], 3), photos);
      ASSERT_EQ(items[i - 1]["command"], io::mav::NAV_WAYPOINT);  // fired on reaching it
      const auto& mw = m.waypoints[w - 1];
      EXPECT_EQ(mw.photo, photos - 1);
      // The gimbal was turned to this photo's pitch on the way (to within the 1 degree below which
      // no command is spent).
      EXPECT_NEAR(pitch, rad2deg(f.plan.viewpoints[photos - 1].pose.pitch_rad), 1.0);
    }
    if (c != io::mav::NAV_WAYPOINT) continue;
    ASSERT_LT(w, m.waypoints.size());
    const auto& mw = m.waypoints[w];
    const Vec3 p = kGeo.to_local({param(items[i], 4), param(items[i], 5), m.home.height_m + param(items[i], 6)});
    EXPECT_LT((p - mw.local_m).norm(), 0.01) << w;
    EXPECT_NEAR(param(items[i], 6), mw.local_m.z() - m.home_m.z(), 0.01) << w;  // height above home
    EXPECT_EQ(param(items[i], 0), 0.0);  // no hold
    EXPECT_GT(param(items[i], 1), 0.0);  // never 0: PX4 would take NAV_ACC_RAD
    if (mw.corner_radius_m > 0) {
      EXPECT_NEAR(param(items[i], 1), mw.corner_radius_m, 1e-12);
    }
    EXPECT_NEAR(angle_diff(kGeo.yaw_rad(p, param(items[i], 3)), mw.yaw_rad), 0.0, 1e-6);
    // The speed in force on the leg to here is the trajectory's there.
    const double leg_speed = w == 0 ? m.speed_mps : m.waypoints[w - 1].speed_mps;
    EXPECT_NEAR(speed, leg_speed, 1e-12) << w;
    ++w;
  }
  EXPECT_EQ(w, m.waypoints.size());
  EXPECT_EQ(photos, 8);
  // The waypoints are the reduction's after the start (home), and the hover above home at the end.
  ASSERT_EQ(m.waypoints.size(), f.path.waypoints.size() - 1);
  for (std::size_t k = 0; k + 1 < m.waypoints.size(); ++k)
    EXPECT_LT((m.waypoints[k].local_m - f.path.waypoints[k + 1].position).norm(), 1e-9);
  EXPECT_LT((m.waypoints.back().local_m - Vec3(12, 0, 2.5)).norm(), 0.01);
}

// PX4 takes each waypoint's heading from the waypoint itself, so an aim point that only the heading
// needs (MissionWaypoint::aim without pitch_aim) costs it no gimbal command; ArduPilot, whose
// heading turns evenly between aim points, turns towards it.
TEST(MissionFollow, Px4SpendsNoGimbalCommandOnAnAimPointOnlyTheHeadingNeeds) {
  Follow f = follow("follow-pitch-aim");
  const auto count = [](const io::Mission& m, io::Autopilot a, int command) {
    io::QgcOptions o;
    o.autopilot = a;
    int n = 0;
    for (const auto& plan : io::qgc_plans(m, o))
      for (const auto& item : plan["mission"]["items"]) n += item["command"].get<int>() == command;
    return n;
  };
  std::size_t k = 0;
  while (k < f.mission.waypoints.size() && (f.mission.waypoints[k].photo >= 0 || f.mission.waypoints[k].aim)) ++k;
  ASSERT_LT(k + 1, f.mission.waypoints.size()) << "the ring's mission has a waypoint between photos";
  const int px4_gimbal = count(f.mission, io::Autopilot::px4, io::mav::DO_GIMBAL_MANAGER_PITCHYAW);
  const int px4_items = static_cast<int>(io::qgc_plans(f.mission, {}).front()["mission"]["items"].size());
  const int yaws = count(f.mission, io::Autopilot::ardupilot, io::mav::CONDITION_YAW);
  f.mission.waypoints[k].aim = true;
  EXPECT_EQ(count(f.mission, io::Autopilot::px4, io::mav::DO_GIMBAL_MANAGER_PITCHYAW), px4_gimbal);
  EXPECT_EQ(static_cast<int>(io::qgc_plans(f.mission, {}).front()["mission"]["items"].size()), px4_items);
  EXPECT_EQ(count(f.mission, io::Autopilot::ardupilot, io::mav::CONDITION_YAW), yaws + 1);
}

TEST(MissionFollow, LegsReadBackStayClearOfTheCloud) {
  const Follow f = follow("follow-clear");
  const auto back = qgc_waypoints(io::qgc_plans(f.mission, {}), f.mission);
  Vec3 prev = f.mission.takeoff_top_m;
  double worst = std::numeric_limits<double>::infinity();
  for (const Vec3& p : back) {
    worst = std::min(worst, segment_clearance(prev, p, f.cloud));
    prev = p;
  }
  EXPECT_GE(worst, 0.3);
  EXPECT_NEAR(worst, f.path.min_leg_clearance_m, 0.01);
}

TEST(MissionFollow, ArduPilotShootsAndTurnsWhenItLeavesAWaypoint) {
  const Follow f = follow("follow-ardupilot");
  io::QgcOptions o;
  o.autopilot = io::Autopilot::ardupilot;
  const auto plans = io::qgc_plans(f.mission, o);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_TRUE(test::validate_qgc_plan(plans.front()).empty());
  const auto& items = plans.front()["mission"]["items"];
  // ArduPilot starts the items after waypoint k + 1 on leaving k: a photo at k is captured there,
  // then the mount and (last, since it gates what follows) the heading turn towards the next photo.
  std::vector<int> nav;  // indices of the navigation items
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int c = items[i]["command"];
    if (c == io::mav::NAV_WAYPOINT || c == io::mav::NAV_LAND || c == io::mav::NAV_TAKEOFF) nav.push_back(static_cast<int>(i));
  }
  int photos = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i]["command"] != io::mav::IMAGE_START_CAPTURE) continue;
    ++photos;
    // The navigation item before this capture is the one after the photo's waypoint.
    int before = -1;
    for (int n : nav)
      if (n < static_cast<int>(i)) before = n;
    ASSERT_GE(before, 1);
    const int waypoint_index = static_cast<int>(std::count_if(nav.begin(), nav.end(), [&](int n) { return n < before; })) - 2;
    ASSERT_GE(waypoint_index, 0);
    EXPECT_EQ(f.mission.waypoints[static_cast<std::size_t>(waypoint_index)].photo, photos - 1);
    if (photos < 8) {
      // Then the mount, when the next photo's pitch is a degree or more from the one in force (the
      // ring's are all the same: no mount), and last the heading turn.
      std::size_t y = i + 1;
      while (items[y]["command"] == io::mav::DO_CHANGE_SPEED || items[y]["command"] == io::mav::DO_MOUNT_CONTROL) {
        if (items[y]["command"] == io::mav::DO_MOUNT_CONTROL) {
          EXPECT_NEAR(param(items[y], 0), rad2deg(f.plan.viewpoints[photos].pose.pitch_rad), 1e-9);
        }
        ++y;
      }
      ASSERT_EQ(items[y]["command"], io::mav::CONDITION_YAW) << i;
      // The next photo's heading, turned the way the plan turns.
      const auto& next = *std::find_if(f.mission.waypoints.begin(), f.mission.waypoints.end(),
                                       [&](const io::MissionWaypoint& w) { return w.photo == photos; });
      EXPECT_NEAR(param(items[y], 0), next.heading_deg, 1e-9);
      EXPECT_EQ(param(items[y], 2), -1.0);  // yaw grows around the ring: heading turns counter-clockwise
      EXPECT_GT(param(items[y], 1), 0.0);
      const int after = y + 1 < items.size() ? static_cast<int>(items[y + 1]["command"]) : -1;
      EXPECT_TRUE(after == io::mav::NAV_WAYPOINT || after == io::mav::NAV_LAND || after == -1) << "CONDITION_YAW last";
    }
  }
  EXPECT_EQ(photos, 8);
}

TEST(MissionFollow, SplitPlansContinueOneAnother) {
  const Follow f = follow("follow-split");
  for (const auto autopilot : {io::Autopilot::px4, io::Autopilot::ardupilot}) {
    io::QgcOptions o;
    o.autopilot = autopilot;
    const auto whole = io::qgc_plans(f.mission, o);
    o.max_items = 20;
    const auto parts = io::qgc_plans(f.mission, o);
    ASSERT_GT(parts.size(), 2u);
    std::vector<int> captures;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      const auto& items = parts[p]["mission"]["items"];
      EXPECT_TRUE(test::validate_qgc_plan(parts[p]).empty());
      EXPECT_LE(items.size(), 20u);
      EXPECT_EQ(items.front()["command"] == io::mav::NAV_TAKEOFF, p == 0);
      if (p > 0) {
        EXPECT_EQ(items.front()["command"], io::mav::DO_CHANGE_SPEED);  // the speed it continues at
      }
      EXPECT_EQ(items.back()["command"] == io::mav::NAV_LAND, p + 1 == parts.size());
      for (const auto& it : items)
        if (it["command"] == io::mav::IMAGE_START_CAPTURE) captures.push_back(static_cast<int>(param(it, 3)));
    }
    EXPECT_EQ(captures, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
    // Together they fly the same waypoints as the whole.
    const auto a = qgc_waypoints(whole, f.mission), b = qgc_waypoints(parts, f.mission);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT((a[k] - b[k]).norm(), 1e-9);
  }
}

std::string text(const XMLElement* parent, const char* child) {
  const XMLElement* e = parent ? parent->FirstChildElement(child) : nullptr;
  return e && e->GetText() ? e->GetText() : "";
}
double number(const XMLElement* parent, const char* child) { return std::stod(text(parent, child)); }

TEST(MissionFollow, WpmlFliesThroughWithSpeedsAndTheGimbalTurningAlongTheLegs) {
  const Follow f = follow("follow-wpml");
  const io::Mission& m = f.mission;
  const auto path = test::temp_dir("follow-wpml-file") / "mission.kmz";
  io::write_kmz(path, io::wpml_files(m, {}));
  const auto entries = io::read_zip(path);
  ASSERT_EQ(entries.size(), 2u);
  XMLDocument d;
  ASSERT_EQ(d.Parse(entries[1].data.c_str()), tinyxml2::XML_SUCCESS);
  const XMLElement* folder = d.RootElement()->FirstChildElement("Document")->FirstChildElement("Folder");
  std::vector<const XMLElement*> pms;
  for (const XMLElement* pm = folder->FirstChildElement("Placemark"); pm; pm = pm->NextSiblingElement("Placemark"))
    pms.push_back(pm);
  ASSERT_EQ(pms.size(), m.waypoints.size() + 1);  // the top of the climb, then the waypoints
  int photos = 0, turns = 0;
  for (std::size_t i = 0; i < pms.size(); ++i) {
    const XMLElement* pm = pms[i];
    std::stringstream c(text(pm->FirstChildElement("Point"), "coordinates"));
    double lon = 0, lat = 0;
    char comma = 0;
    c >> lon >> comma >> lat;
    const Vec3 p = kGeo.to_local({lat, lon, m.home.height_m + number(pm, "wpml:executeHeight")});
    const Vec3 expect = i == 0 ? m.takeoff_top_m : m.waypoints[i - 1].local_m;
    EXPECT_LT((p - expect).norm(), 0.01) << i;
    const double speed = i == 0 ? m.speed_mps : m.waypoints[i - 1].speed_mps;
    if (i + 1 < pms.size()) {
      EXPECT_NEAR(number(pm, "wpml:waypointSpeed"), speed, 0.005) << i;
    }
    const XMLElement* turn = pm->FirstChildElement("wpml:waypointTurnParam");
    const bool inner = i > 0 && i + 1 < pms.size();
    EXPECT_EQ(text(turn, "wpml:waypointTurnMode"),
              inner ? "toPointAndPassWithContinuityCurvature" : "toPointAndStopWithDiscontinuityCurvature") << i;
    if (inner) {
      EXPECT_NEAR(number(turn, "wpml:waypointTurnDampingDist"), m.waypoints[i - 1].corner_radius_m, 0.005);
      EXPECT_EQ(text(pm, "wpml:useStraightLine"), "1");
    }
    for (const XMLElement* g = pm->FirstChildElement("wpml:actionGroup"); g; g = g->NextSiblingElement("wpml:actionGroup")) {
      const std::string trigger = text(g->FirstChildElement("wpml:actionTrigger"), "wpml:actionTriggerType");
      const XMLElement* a = g->FirstChildElement("wpml:action");
      if (trigger == "reachPoint") {
        EXPECT_EQ(text(a, "wpml:actionActuatorFunc"), "takePhoto");
        EXPECT_EQ(m.waypoints[i - 1].photo, photos++);
      } else {
        EXPECT_EQ(trigger, "betweenAdjacentPoints");
        EXPECT_EQ(text(a, "wpml:actionActuatorFunc"), "gimbalEvenlyRotate");
        EXPECT_EQ(number(g, "wpml:actionGroupStartIndex"), i);
        EXPECT_EQ(number(g, "wpml:actionGroupEndIndex"), i + 1);
        ASSERT_LT(i, m.waypoints.size());
        EXPECT_NEAR(number(a->FirstChildElement("wpml:actionActuatorFuncParam"), "wpml:gimbalPitchRotateAngle"),
                    m.waypoints[i].gimbal_command_deg, 0.005);
        ++turns;
      }
    }
  }
  EXPECT_EQ(photos, 8);
  EXPECT_GT(turns, 8);
}

// A slower speed on a leg too short for the vehicle to reach the speed in force changes nothing
// and is dropped; one that slows a long leg stays. A hairpin of 0.6 m between two right-angle turns
// (radius 0.29 m: 0.54 m/s through each at 1 m/s^2) peaks below 1 m/s whatever it is told; the
// 20 m leg after it at 1 m/s is slower than 2 m/s.
TEST(MissionFollow, SpeedChangesTheVehicleCannotFeelAreDropped) {
  io::Mission m;
  m.mode = io::FlightMode::trajectory;
  m.takeoff_top_m = Vec3(0, 0, 2.5);
  m.speed_mps = 2.0;
  const auto add = [&](const Vec3& p, double speed, double radius) {
    io::MissionWaypoint w;
    w.local_m = p;
    w.speed_mps = speed;
    w.corner_radius_m = w.ball_radius_m = radius;
    m.waypoints.push_back(w);
  };
  add(Vec3(20, 0, 2.5), 1.5, 0.29);    // the hairpin's leg: told 1.5 m/s
  add(Vec3(20, 0.6, 2.5), 2.0, 0.29);
  add(Vec3(0, 0.6, 2.5), 1.0, 1.0);    // a long leg at 1 m/s
  add(Vec3(0, 20.6, 2.5), 0.0, 0.0);
  const mission::VehicleLimits limits;
  const auto px4 = [&] { return io::estimate_mission(m, "qgc", io::Autopilot::px4, limits, 0.0).total_s(); };
  const auto ardupilot = [&] { return io::estimate_mission(m, "qgc", io::Autopilot::ardupilot, limits, 0.0).total_s(); };
  const auto speed_items = [&] {
    const auto plans = io::qgc_plans(m, {});
    int n = 0;
    for (const auto& item : plans.front()["mission"]["items"]) n += item["command"].get<int>() == io::mav::DO_CHANGE_SPEED;
    return n;
  };
  const double px4_before = px4(), ardupilot_before = ardupilot();
  const int items_before = speed_items();
  EXPECT_EQ(io::drop_idle_speed_changes(m, limits), 1);
  EXPECT_EQ(m.waypoints[0].speed_mps, 2.0);
  EXPECT_EQ(m.waypoints[2].speed_mps, 1.0);
  EXPECT_EQ(speed_items(), items_before - 2);  // neither the change to 1.5 nor the one back to 2
  EXPECT_NEAR(px4(), px4_before, 1e-3);
  EXPECT_NEAR(ardupilot(), ardupilot_before, 1e-3);
  // Told to slow the long leg instead, the vehicle would: that change stays.
  m.waypoints[1].speed_mps = 1.0;
  EXPECT_EQ(io::drop_idle_speed_changes(m, limits), 0);
  EXPECT_EQ(m.waypoints[1].speed_mps, 1.0);
}

TEST(MissionFollow, EstimateFollowsTheTrajectoryAndBeatsStopAndGo) {
  const Follow f = follow("follow-estimate");
  io::MissionLimits limits;
  const auto follow_check = io::check_mission(f.mission, limits, "qgc", 10, 500);
  const auto path_check = io::check_mission(io::build_mission(f.plan, kGeo, {}), limits, "qgc", 10, 500);
  const double trajectory = f.plan.trajectory->duration_s();
  const double follow_s = follow_check.estimate.without_takeoff_landing_s();
  EXPECT_LT(follow_s, 1.15 * trajectory);
  EXPECT_GT(follow_s, 0.85 * trajectory);
  EXPECT_LT(follow_s, 0.8 * path_check.estimate.without_takeoff_landing_s());  // 8 photos: the presets test checks 25 %
  EXPECT_GT(follow_check.estimate.takeoff_s, 0.0);
  EXPECT_GT(follow_check.estimate.landing_s, 0.0);
  EXPECT_EQ(path_check.estimate.stops, 8 + 2);  // each viewpoint holds, and the two ends
  // The summary says how the estimate was made and what it is compared with.
  const json j = json::parse(io::check_to_json({follow_check}, f.mission));
  EXPECT_EQ(j["mode"], "trajectory");
  EXPECT_EQ(j["photos_from"], "viewpoints");
  EXPECT_NEAR(j["trajectory_execution_time_s"].get<double>(), trajectory, 1e-9);
  EXPECT_NEAR(j["exports"][0]["estimated_flight_s"].get<double>(), follow_check.estimate.total_s(), 1e-9);
}

}  // namespace
}  // namespace fcplan
