// `fcplan export` end to end: a plan folder by hand in, mission files and the check summary out.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/io/mission/qgc_plan.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using test::run_export;
const auto run = [](const std::string& args, const std::filesystem::path& dir) { return run_export(args, dir); };

TEST(MissionCli, ExportsAllFormatsWithTheCheckSummary) {
  const auto dir = test::temp_dir("cli-export");
  test::write_plan(dir, test::ring_plan(), R"({"parameters": {"limits.v_max_mps": "3.0"}})");
  // Every viewpoint looks down by about 17 degrees, above the -20 degree maximum given: refused
  // as a rejected plan is, naming the viewpoints; nothing is written.
  const std::string args = dir.string() + " --origin 47.3977,8.5456,488 --format all --gimbal-pitch-range -90,-20";
  auto r = run(args, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot take 8 of the 8 photos"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("viewpoint 7 (-17.1 deg)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mission.plan"));
  // The plan folder has no trajectory: the stop-and-go path, said so.
  r = run(args + " --force", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no trajectory_pieces.json"), std::string::npos) << r.err;
  for (const char* f : {"mission.plan", "mission.kmz", "mission.kml", "mission_check.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream plan_in(dir / "mission.plan");
  const auto plan = nlohmann::json::parse(plan_in);
  EXPECT_TRUE(test::validate_qgc_plan(plan).empty());
  EXPECT_EQ(plan["mission"]["cruiseSpeed"], 3.0);  // from report.json
  std::ifstream check_in(dir / "mission_check.json");
  const auto check = nlohmann::json::parse(check_in);
  ASSERT_EQ(check["exports"].size(), 3u);
  EXPECT_EQ(check["exports"][0]["format"], "qgc");
  EXPECT_EQ(check["exports"][0]["photos"], 8);
  // --force exports them clamped: 8 warnings naming each viewpoint, printed and in the summary.
  int gimbal = 0;
  for (const auto& w : check["exports"][0]["warnings"]) gimbal += w["code"] == "gimbal_range";
  EXPECT_EQ(gimbal, 8);
  for (int k = 0; k < 8; ++k) EXPECT_NE(r.err.find("viewpoint " + std::to_string(k) + " "), std::string::npos) << k;
}

// --home moves takeoff and landing and makes every height relative to it (issue 10: "Home is the
// start position unless --home x,y,z says otherwise; altitudes are relative to it").
TEST(MissionCli, HomeOptionMovesTakeoffLandingAndTheHeightDatum) {
  const auto dir = test::temp_dir("cli-home");
  test::write_plan(dir, test::ring_plan());  // starts and ends at (12, 0, 0); viewpoints at z = 6
  const auto r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc --home 14,0,1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "mission.plan");
  const auto plan = nlohmann::json::parse(in);
  const auto geo = io::Georeference::local_tangent(test::test_origin(), 90.0);
  const auto& home = plan["mission"]["plannedHomePosition"];
  const Vec3 home_back = geo.to_local({home[0].get<double>(), home[1].get<double>(), home[2].get<double>()});
  EXPECT_LT((home_back - Vec3(14, 0, 1)).norm(), 0.01);
  const auto& items = plan["mission"]["items"];
  const auto at = [&](const nlohmann::json& it) {
    return geo.to_local({it["params"][4].get<double>(), it["params"][5].get<double>(), home[2].get<double>()});
  };
  EXPECT_EQ(items.front()["command"], io::mav::NAV_TAKEOFF);
  EXPECT_LT((at(items.front()) - Vec3(14, 0, 1)).head<2>().norm(), 0.01);
  // The 8 viewpoints and the 2 climb points are 6 m up in the plan: 5 m above this home.
  int at_five = 0;
  for (const auto& it : items)
    if (it["command"] == io::mav::NAV_WAYPOINT && std::abs(it["params"][6].get<double>() - 5.0) < 0.01) ++at_five;
  EXPECT_EQ(at_five, 10);
  // The path ends at its start, not at this home: no landing is invented, and the check says why.
  EXPECT_NE(items.back()["command"], io::mav::NAV_LAND);
  std::ifstream check_in(dir / "mission_check.json");
  const auto check = nlohmann::json::parse(check_in);
  std::string codes;
  for (const auto& w : check["exports"][0]["warnings"]) codes += w["code"].get<std::string>() + " ";
  EXPECT_NE(codes.find("start_not_home"), std::string::npos) << codes;
  EXPECT_NE(codes.find("no_return"), std::string::npos) << codes;
}

TEST(MissionCli, WarnsLoudlyWhenThePathDoesNotReturn) {
  const auto dir = test::temp_dir("cli-noreturn");
  test::RingOptions o;
  o.return_home = false;
  test::write_plan(dir, test::ring_plan(o));
  const auto out = dir / "custom.plan";
  const auto r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc --autopilot ardupilot --out " + out.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_NE(r.err.find("DOES NOT RETURN HOME"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does NOT return home"), std::string::npos) << r.err;
}

TEST(MissionCli, BadInputNamesTheFlag) {
  const auto dir = test::temp_dir("cli-bad");
  test::write_plan(dir, test::ring_plan());
  auto r = run(dir.string() + " --origin 47.3977,8.5456 --format qgc", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--origin"), std::string::npos) << r.err;
  r = run(dir.string() + " --format qgc", dir);  // neither --origin nor --utm
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--utm"), std::string::npos) << r.err;
  r = run(dir.string() + " --utm 48N --origin 1,2,3 --format qgc", dir);
  EXPECT_EQ(r.code, 2);
  r = run(dir.string() + " --utm 99N --format kml", dir);
  EXPECT_EQ(r.code, 2);
  r = run(dir.string() + " --origin 1,2,3 --format qgc,kml --out x.plan", dir);
  EXPECT_EQ(r.code, 2);
  r = run((dir / "missing").string() + " --origin 1,2,3 --format kml", dir);
  EXPECT_EQ(r.code, 2);
  r = run(dir.string() + " --origin 1,2,3 --format svg", dir);
  EXPECT_EQ(r.code, 2);
}

TEST(MissionCli, UtmCloudUsesTheReportOffset) {
  const auto dir = test::temp_dir("cli-utm");
  test::write_plan(dir, test::ring_plan(), R"({"cloud": {"offset_m": [444000.0, 3684000.0, 100.0]}})");
  const auto r = run(dir.string() + " --utm 38N --format qgc", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "mission.plan");
  const auto plan = nlohmann::json::parse(in);
  // Home is local (12, 0, 0) + offset = UTM 38N (444012, 3684000): about 33.2936 N, 44.3986 E.
  const auto& home = plan["mission"]["plannedHomePosition"];
  EXPECT_NEAR(home[0].get<double>(), 33.2936, 0.001);
  EXPECT_NEAR(home[1].get<double>(), 44.3986, 0.001);
  EXPECT_NEAR(home[2].get<double>(), 100.0, 1e-9);
}

// Plan files written in the cloud's input frame (UTM already): no offset is added again.
TEST(MissionCli, UtmPlanInTheInputFrameGetsNoOffset) {
  const auto dir = test::temp_dir("cli-utm-input");
  auto plan = test::ring_plan();
  const Vec3 offset(444000.0, 3684000.0, 100.0);
  for (auto& v : plan.viewpoints) v.pose.position += offset;
  for (auto& w : plan.path) w.pose.position += offset;
  EXPECT_TRUE(io::plan_in_utm_coordinates(plan));
  EXPECT_FALSE(io::plan_in_utm_coordinates(test::ring_plan()));
  test::write_plan(dir, plan, R"({"cloud": {"offset_m": [444000.0, 3684000.0, 100.0]}})");
  const auto r = run(dir.string() + " --utm 38N --format qgc", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir / "mission.plan");
  const auto home = nlohmann::json::parse(in)["mission"]["plannedHomePosition"];
  EXPECT_NEAR(home[0].get<double>(), 33.2936, 0.001);  // the same place as with the local frame
  EXPECT_NEAR(home[1].get<double>(), 44.3986, 0.001);
}

// A UTM plan given --origin (a local frame) would be placed thousands of km away, near a pole:
// refused, naming the offset and --utm. Nothing is written.
TEST(MissionCli, UtmPlanWithALocalOriginIsRefused) {
  const auto dir = test::temp_dir("cli-utm-origin");
  auto plan = test::ring_plan();
  for (auto& v : plan.viewpoints) v.pose.position += Vec3(444000.0, 3684000.0, 100.0);
  for (auto& w : plan.path) w.pose.position += Vec3(444000.0, 3684000.0, 100.0);
  test::write_plan(dir, plan, R"({"cloud": {"offset_m": [444000.0, 3684000.0, 100.0]}})");
  const auto r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--utm ZONE"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("444000.0"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mission.plan"));
  // The same plan in local metres exports.
  test::write_plan(dir, test::ring_plan(), R"({"cloud": {"offset_m": [444000.0, 3684000.0, 100.0]}})");
  EXPECT_EQ(run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc", dir).code, 0);
}

// One format at a time: mission_check.json keeps the other formats' checks of the same mission,
// and starts again for another origin.
TEST(MissionCli, CheckSummaryKeepsTheOtherFormatsOfTheSameMission) {
  const auto dir = test::temp_dir("cli-summary");
  test::write_plan(dir, test::ring_plan());
  const auto formats = [&] {
    std::ifstream in(dir / "mission_check.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    std::vector<std::string> out;
    for (const auto& e : summary["exports"]) out.push_back(e["format"].get<std::string>());
    return out;
  };
  ASSERT_EQ(run(dir.string() + " --origin 47.3977,8.5456,488 --format kml", dir).code, 0);
  ASSERT_EQ(run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc", dir).code, 0);
  EXPECT_EQ(formats(), (std::vector<std::string>{"qgc", "kml"}));
  ASSERT_EQ(run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc", dir).code, 0);
  EXPECT_EQ(formats(), (std::vector<std::string>{"qgc", "kml"}));
  ASSERT_EQ(run(dir.string() + " --origin 47.5,8.5456,488 --format wpml", dir).code, 0);
  EXPECT_EQ(formats(), (std::vector<std::string>{"wpml"}));
}

// A rejected plan (report.json lists violations) is not exported unless --force says so.
TEST(MissionCli, RejectedPlanNeedsForce) {
  const auto dir = test::temp_dir("cli-rejected");
  test::write_plan(dir, test::ring_plan(), R"({"violations": ["speed 3.1 m/s above limits.v_max_mps 2.0 m/s"]})");
  auto r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rejected plan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("speed 3.1 m/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mission.plan"));
  r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc --force", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("exporting a rejected plan"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "mission.plan"));
  // --speed must be positive when given; above the plan's limit it warns.
  r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc --force --speed 0", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--speed 0"), std::string::npos) << r.err;
  r = run(dir.string() + " --origin 47.3977,8.5456,488 --format qgc --force --speed nan", dir);
  EXPECT_EQ(r.code, 2) << "a NaN speed was taken as no speed given: " << r.err;
  EXPECT_NE(r.err.find("--speed nan"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fcplan
