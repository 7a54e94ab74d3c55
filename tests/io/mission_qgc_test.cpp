#include <gtest/gtest.h>

#include <fstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using nlohmann::json;
const auto kGeo = io::Georeference::local_tangent(test::test_origin(), 90.0);

double param(const json& item, int i) {
  const auto& v = item["params"][i];
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

// Writes the plan, reads it back from the file and validates it.
json round_trip(const io::Mission& m, const io::QgcOptions& o, const std::string& name) {
  const auto path = test::temp_dir(name) / "mission.plan";
  io::write_qgc_plan(path, io::qgc_plans(m, o).front());
  std::ifstream in(path);
  const json j = json::parse(in);
  const auto problems = test::validate_qgc_plan(j);
  EXPECT_TRUE(problems.empty()) << problems.front();
  return j;
}

// The NAV_WAYPOINT items back in the plan frame (consecutive duplicates merged).
std::vector<Vec3> waypoints_back(const json& j, const io::Mission& m) {
  std::vector<Vec3> out;
  for (const auto& it : j["mission"]["items"]) {
    if (it["command"] != io::mav::NAV_WAYPOINT) continue;
    EXPECT_EQ(it["frame"], io::mav::FRAME_GLOBAL_RELATIVE_ALT);
    const Vec3 p = kGeo.to_local({param(it, 4), param(it, 5), m.home.height_m + param(it, 6)});
    if (out.empty() || (out.back() - p).norm() > 1e-9) out.push_back(p);
  }
  return out;
}

TEST(MissionQgc, Px4PlanParsesBackAndMatchesThePlanWithinOneCentimetre) {
  const auto plan = test::ring_plan();
  const auto m = io::build_mission(plan, kGeo, {});
  const json j = round_trip(m, {}, "qgc-px4");
  EXPECT_EQ(j["mission"]["firmwareType"], 12);
  const auto& items = j["mission"]["items"];
  EXPECT_EQ(items.front()["command"], io::mav::NAV_TAKEOFF);
  EXPECT_NEAR(param(items.front(), 6), 2.5, 1e-12);
  EXPECT_EQ(items[1]["command"], io::mav::DO_CHANGE_SPEED);
  EXPECT_EQ(param(items[1], 1), 2.0);  // limits.v_max_mps default
  EXPECT_EQ(items.back()["command"], io::mav::NAV_LAND);
  EXPECT_LT((kGeo.to_local({param(items.back(), 4), param(items.back(), 5), m.home.height_m}) - Vec3(12, 0, 0)).norm(), 0.01);

  // Flight order: climb point, viewpoints 0..7, climb point, hover above home.
  std::vector<Vec3> expected{Vec3(12, 0, 6)};
  for (const auto& v : plan.viewpoints) expected.push_back(v.pose.position);
  expected.push_back(Vec3(12, 0, 6));
  expected.push_back(Vec3(12, 0, 2.5));
  const auto back = waypoints_back(j, m);
  ASSERT_EQ(back.size(), expected.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_LT((back[i] - expected[i]).norm(), 0.01) << "waypoint " << i;
}

TEST(MissionQgc, Px4PointsTheGimbalBeforeAndShootsAfterEachViewpoint) {
  auto plan = test::ring_plan();
  plan.viewpoints[2].pose.pitch_rad = deg2rad(50.0);  // beyond the gimbal: clamped to +30
  io::MissionOptions o;
  o.gimbal_pitch_min_deg = -90.0;
  o.gimbal_pitch_max_deg = 30.0;
  const auto m = io::build_mission(plan, kGeo, o);
  const json j = round_trip(m, {}, "qgc-px4-gimbal");
  const auto& items = j["mission"]["items"];
  int photos = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i]["command"] != io::mav::IMAGE_START_CAPTURE) continue;
    ++photos;
    EXPECT_EQ(param(items[i], 2), 1.0);       // one image
    EXPECT_EQ(param(items[i], 3), photos);    // sequence number from 1
    ASSERT_GE(i, 2u);
    const auto& wp = items[i - 1];
    const auto& gimbal = items[i - 2];
    ASSERT_EQ(wp["command"], io::mav::NAV_WAYPOINT);
    ASSERT_EQ(gimbal["command"], io::mav::DO_GIMBAL_MANAGER_PITCHYAW);
    const auto& vp = plan.viewpoints[photos - 1].pose;
    const double expect_pitch = photos - 1 == 2 ? 30.0 : rad2deg(vp.pitch_rad);
    EXPECT_NEAR(param(gimbal, 0), expect_pitch, 1e-9);
    EXPECT_TRUE(std::isnan(param(gimbal, 2)));  // rates unset: null in the file
    EXPECT_EQ(param(wp, 0), 1.0);               // hold before the photo
    // The vehicle yaw (param 4, heading) maps back onto the viewpoint's yaw.
    const Vec3 p = kGeo.to_local({param(wp, 4), param(wp, 5), m.home.height_m + param(wp, 6)});
    EXPECT_NEAR(angle_diff(kGeo.yaw_rad(p, param(wp, 3)), vp.yaw_rad), 0.0, 1e-6);
  }
  EXPECT_EQ(photos, 8);
}

TEST(MissionQgc, ArduPilotUsesMountControlAndConditionYaw) {
  const auto plan = test::ring_plan();
  const auto m = io::build_mission(plan, kGeo, {});
  io::QgcOptions o;
  o.autopilot = io::Autopilot::ardupilot;
  const json j = round_trip(m, o, "qgc-ardupilot");
  EXPECT_EQ(j["mission"]["firmwareType"], 3);
  int mounts = 0, yaws = 0, photos = 0;
  const auto& items = j["mission"]["items"];
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int c = items[i]["command"];
    if (c == io::mav::DO_MOUNT_CONTROL) {
      ++mounts;
      EXPECT_EQ(param(items[i], 6), 2.0);  // MAV_MOUNT_MODE_MAVLINK_TARGETING
    }
    if (c == io::mav::CONDITION_YAW) ++yaws;
    if (c == io::mav::IMAGE_START_CAPTURE) {
      ++photos;
      // ... fired right after the viewpoint's second waypoint, at the same position
      ASSERT_EQ(items[i - 1]["command"], io::mav::NAV_WAYPOINT);
      ASSERT_EQ(items[i - 4]["command"], io::mav::NAV_WAYPOINT);
      EXPECT_EQ(items[i - 1]["params"][4], items[i - 4]["params"][4]);
      EXPECT_EQ(items[i - 1]["params"][5], items[i - 4]["params"][5]);
    }
    EXPECT_NE(c, io::mav::DO_GIMBAL_MANAGER_PITCHYAW);
  }
  EXPECT_EQ(mounts, 8);
  EXPECT_EQ(yaws, 8);
  EXPECT_EQ(photos, 8);
  const auto back = waypoints_back(j, m);
  EXPECT_EQ(back.size(), 11u);  // the doubled viewpoint waypoints are one position each
}

TEST(MissionQgc, NoLandingWhenThePathDoesNotReturn) {
  test::RingOptions ro;
  ro.return_home = false;
  const auto m = io::build_mission(test::ring_plan(ro), kGeo, {});
  const json j = round_trip(m, {}, "qgc-noreturn");
  for (const auto& it : j["mission"]["items"]) {
    EXPECT_NE(it["command"], io::mav::NAV_LAND);
    EXPECT_NE(it["command"], io::mav::NAV_RETURN_TO_LAUNCH);
  }
}

TEST(MissionQgc, ValidatorRejectsBrokenPlans) {
  const auto m = io::build_mission(test::ring_plan(), kGeo, {});
  json good = io::qgc_plans(m, {}).front();
  EXPECT_TRUE(test::validate_qgc_plan(good).empty());
  json bad = good;
  bad["fileType"] = "Mission";
  bad["mission"]["items"][3]["params"].erase(0);
  bad["mission"]["items"][4]["doJumpId"] = 99;
  bad["mission"].erase("plannedHomePosition");
  EXPECT_EQ(test::validate_qgc_plan(bad).size(), 4u);
}

}  // namespace
}  // namespace fcplan
