// `fcplan export` of a plan of sorties (issue 22): one mission per sortie, mission_01.plan,
// mission_02.plan, ..., each read back: a valid QGroundControl plan that takes off, flies that
// sortie's path and lands at home; no whole-plan mission.plan.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "fcplan/io/mission/georeference.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/sortie_files.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(MissionSortiesCli, ExportsOneMissionPerSortieInOrder) {
  const auto dir = test::temp_dir("cli-sorties");
  const auto out = dir / "plan";
  const auto planned = test::plan_cylinder_sorties(dir, "--no-view");
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  const auto sorties = read_json(out / "sorties.json");
  const std::size_t n = sorties["sorties"].size();
  ASSERT_GE(n, 2u);
  EXPECT_FALSE(std::filesystem::exists(out / "trajectory.csv"));  // several sorties: none at the top

  const auto r = test::run_export(out.string() + " --origin 47.3977,8.5456,488 --format qgc", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "mission.plan"));
  EXPECT_FALSE(std::filesystem::exists(out / ("mission_" + io::sortie_dir_name(static_cast<int>(n) + 1) + ".plan")));
  const auto geo = io::Georeference::local_tangent(test::test_origin(), 90.0);
  for (std::size_t k = 1; k <= n; ++k) {
    const auto file = out / ("mission_" + io::sortie_dir_name(static_cast<int>(k)) + ".plan");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const auto check_file = out / ("mission_check_" + io::sortie_dir_name(static_cast<int>(k)) + ".json");
    ASSERT_TRUE(std::filesystem::exists(check_file));
    // The planner held this mission within the budget: the export's own estimate agrees with it.
    const auto check = read_json(check_file);
    const double exported_s = check["exports"].at(0)["estimated_flight_s"].get<double>();
    const double planned_s = sorties["sorties"][k - 1]["mission_estimate_s"].get<double>();
    EXPECT_NEAR(exported_s, planned_s, 0.01 * planned_s) << check_file;
    EXPECT_LE(exported_s, 90.0) << check_file;
    EXPECT_EQ(r.err.find("over mission.flight_budget_s"), std::string::npos) << r.err;
    const auto plan = read_json(file);
    EXPECT_TRUE(test::validate_qgc_plan(plan).empty()) << file;
    const auto& items = plan["mission"]["items"];
    EXPECT_EQ(items.front()["command"], io::mav::NAV_TAKEOFF) << file;
    EXPECT_TRUE(items.back()["command"] == io::mav::NAV_LAND || items.back()["command"] == io::mav::NAV_RETURN_TO_LAUNCH)
        << file;
    // Its waypoints lie on this sortie's trajectory: each within a metre of one of its rows.
    const auto rows =
        io::read_trajectory_csv((out / "sorties" / io::sortie_dir_name(static_cast<int>(k)) / "trajectory.csv").string());
    const auto& home = plan["mission"]["plannedHomePosition"];
    int waypoints = 0;
    for (const auto& it : items) {
      if (it["command"] != io::mav::NAV_WAYPOINT) continue;
      ++waypoints;
      const Vec3 p = geo.to_local({it["params"][4].get<double>(), it["params"][5].get<double>(), home[2].get<double>()});
      double nearest = 1e9;
      for (const auto& row : rows) nearest = std::min(nearest, (row.pose.position - p).head<2>().norm());
      EXPECT_LT(nearest, 1.0) << file;
    }
    EXPECT_GT(waypoints, 0) << file;
  }
}

}  // namespace
}  // namespace fcplan
