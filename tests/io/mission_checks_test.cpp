#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/checks.hpp"
#include "mission_test_support.hpp"

namespace fcplan {
namespace {

const auto kGeo = io::Georeference::local_tangent(test::test_origin());

bool has(const io::MissionCheck& c, const std::string& code, int viewpoint = -2) {
  return std::any_of(c.warnings.begin(), c.warnings.end(), [&](const io::MissionIssue& i) {
    return i.code == code && (viewpoint == -2 || i.viewpoint == viewpoint);
  });
}

io::MissionCheck check(const io::Mission& m, int items = 10) {
  return io::check_mission(m, io::MissionLimits{}, "qgc", items, 500);
}

TEST(MissionBuild, RingPlanFliesEveryViewpointAndLandsAtHome) {
  const auto plan = test::ring_plan();
  const auto m = io::build_mission(plan, kGeo, {});
  EXPECT_TRUE(m.starts_at_home);
  EXPECT_TRUE(m.ends_at_home);
  // climb point, 8 viewpoints, the return over the climb point, the hover above home
  ASSERT_EQ(m.waypoints.size(), 11u);
  EXPECT_EQ(m.waypoints.front().path_row, 1);
  EXPECT_EQ(m.waypoints.back().role, io::WaypointRole::home_hover);
  EXPECT_NEAR(m.waypoints.back().height_m, 2.5, 1e-9);
  for (int k = 0; k < 8; ++k) {
    const auto& w = m.waypoints[1 + k];
    EXPECT_EQ(w.role, io::WaypointRole::photo);
    EXPECT_EQ(w.viewpoint, k);
    EXPECT_LT((w.local_m - plan.viewpoints[k].pose.position).norm(), 1e-12);
    EXPECT_NEAR(w.height_m, 6.0, 0.001);  // z above home, up to the Earth's curvature over 8 m
  }
  const auto c = check(m);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front().message;
  EXPECT_EQ(c.photos, 8);
}

TEST(MissionBuild, PathWithoutReturnIsWarnedAndNotClosed) {
  test::RingOptions o;
  o.return_home = false;
  const auto m = io::build_mission(test::ring_plan(o), kGeo, {});
  EXPECT_FALSE(m.ends_at_home);
  EXPECT_EQ(m.waypoints.back().role, io::WaypointRole::photo);  // nothing invented after it
  EXPECT_NEAR(m.end_distance_to_home_m, std::hypot(12.0 - 8.0 * std::cos(2 * std::numbers::pi * 7 / 8), 8.0 * std::sin(2 * std::numbers::pi * 7 / 8), 6.0), 1e-9);
  const auto c = check(m);
  ASSERT_TRUE(has(c, "no_return"));
  EXPECT_NE(c.warnings.front().message.find("DOES NOT RETURN HOME"), std::string::npos);
}

TEST(MissionBuild, GimbalOutOfRangeIsNamedAndClamped) {
  auto plan = test::ring_plan();
  plan.viewpoints[3].pose.pitch_rad = deg2rad(45.0);
  plan.viewpoints[5].pose.pitch_rad = deg2rad(-95.0);
  io::MissionOptions o;  // a typical DJI enterprise gimbal, narrower than the planner's -85..70
  o.gimbal_pitch_min_deg = -90;
  o.gimbal_pitch_max_deg = 30;
  const auto m = io::build_mission(plan, kGeo, o);
  const auto c = check(m);
  EXPECT_TRUE(has(c, "gimbal_range", 3));
  EXPECT_TRUE(has(c, "gimbal_range", 5));
  EXPECT_EQ(std::count_if(c.warnings.begin(), c.warnings.end(), [](auto& i) { return i.code == "gimbal_range"; }), 2);
  const auto& w3 = m.waypoints[1 + 3];
  EXPECT_NEAR(w3.gimbal_pitch_deg, 45.0, 1e-9);
  EXPECT_EQ(w3.gimbal_command_deg, 30.0);
  EXPECT_NE(c.warnings.front().message.find("viewpoint 3"), std::string::npos);
  // A wider gimbal takes both.
  o.gimbal_pitch_min_deg = -120;
  o.gimbal_pitch_max_deg = 60;
  EXPECT_FALSE(has(check(io::build_mission(plan, kGeo, o)), "gimbal_range"));
}

TEST(MissionBuild, HeightsBelowHomeAndAboveTheCeiling) {
  auto plan = test::ring_plan();
  plan.viewpoints[2].pose.position.z() = 140.0;
  plan.path[2 + 2].pose.position.z() = 140.0;
  io::MissionOptions o;
  o.home_m = Vec3(12, 0, 10);  // home above the ground the path starts on
  const auto c = check(io::build_mission(plan, kGeo, o));
  EXPECT_TRUE(has(c, "above_ceiling", 2));
  EXPECT_FALSE(has(c, "above_ceiling", 1));
  EXPECT_TRUE(has(c, "below_home"));
  EXPECT_TRUE(has(c, "start_not_home"));
  EXPECT_TRUE(has(c, "no_return"));  // the path returns to its start, which is not this home
}

TEST(MissionBuild, ShortAndLongLegsAndItemCount) {
  auto plan = test::ring_plan();
  plan.path.insert(plan.path.begin() + 3, {{plan.viewpoints[0].pose.position + Vec3(0.5, 0, 0), 0, 0}, -1});
  plan.path.insert(plan.path.begin() + 5, {{Vec3(3000, 0, 6), 0, 0}, -1});
  const auto m = io::build_mission(plan, kGeo, {});
  const auto c = io::check_mission(m, io::MissionLimits{}, "qgc", 501, 500);
  EXPECT_TRUE(has(c, "short_leg"));
  EXPECT_TRUE(has(c, "long_leg"));
  EXPECT_TRUE(has(c, "item_count"));
  EXPECT_FALSE(has(io::check_mission(m, io::MissionLimits{}, "qgc", 500, 500), "item_count"));
}

TEST(MissionBuild, MissingViewpointAndBadRowsAreReported) {
  auto plan = test::ring_plan();
  plan.path.erase(plan.path.begin() + 2 + 4);  // viewpoint 4 never flown
  EXPECT_TRUE(has(check(io::build_mission(plan, kGeo, {})), "viewpoint_missing"));
  plan.path[3].viewpoint = 99;
  EXPECT_THROW(io::build_mission(plan, kGeo, {}), InputError);
  EXPECT_THROW(io::build_mission(io::PlanFolder{}, kGeo, {}), InputError);
  io::MissionOptions bad;
  bad.gimbal_pitch_min_deg = 10;
  bad.gimbal_pitch_max_deg = -10;
  EXPECT_THROW(io::build_mission(test::ring_plan(), kGeo, bad), InputError);
}

TEST(MissionBuild, ReadsSpeedAndOffsetFromTheReport) {
  const auto dir = std::filesystem::temp_directory_path() / "fcplan-test-mission-report";
  std::filesystem::remove_all(dir);
  test::write_plan(dir, test::ring_plan(),
                   R"({"parameters": {"limits.v_max_mps": "3.5", "limits.yaw_rate_max_radps": 0.8},
                       "cloud": {"offset_m": [465000.0, 5249000.0, 400.0]}})");
  const auto plan = io::read_plan_folder(dir);
  EXPECT_TRUE(plan.has_report);
  ASSERT_TRUE(plan.v_max_mps);
  EXPECT_EQ(*plan.v_max_mps, 3.5);
  EXPECT_EQ(plan.yaw_rate_max_radps.value_or(0), 0.8);
  ASSERT_TRUE(plan.cloud_offset_m);
  EXPECT_EQ(*plan.cloud_offset_m, Vec3(465000.0, 5249000.0, 400.0));
  EXPECT_EQ(plan.path.size(), test::ring_plan().path.size());
  EXPECT_THROW(io::read_plan_folder(dir / "nope"), InputError);
}

}  // namespace
}  // namespace fcplan
