// photos.csv end to end: `fcplan plan` writes it beside trajectory.csv, in the input cloud's frame,
// in time order, with one photo at each viewpoint, and reads back as written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fcplan/io/plan_files.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
CliRun run(const std::string& args) { return test::run_cli(args); }

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// A cylinder moved far from the origin (the plan is made in a local frame and written in this one),
// planned into dir/plan.
fs::path plan_cylinder(const fs::path& dir) {
  std::ofstream out(dir / "c.xyz");
  out.precision(12);
  for (const Vec3& p : scenes::cylinder().points) out << p.x() + 1000.0 << ' ' << p.y() - 500.0 << ' ' << p.z() << '\n';
  out.close();
  const CliRun r = run("plan " + (dir / "c.xyz").string() + " --out " + (dir / "plan").string() +
                       " --set trajectory.max_iterations=30 --no-view");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "plan";
}

TEST(PhotosCsv, EveryPlanFolderHasThePhotosInTimeOrderWithOneAtEachViewpoint) {
  const fs::path plan = plan_cylinder(test::temp_dir("photos-csv"));
  ASSERT_TRUE(fs::exists(plan / "photos.csv"));
  const auto photos = io::read_photos_csv((plan / "photos.csv").string());
  const auto viewpoints = io::read_viewpoints_csv((plan / "viewpoints.csv").string());
  const auto trajectory = io::read_any_trajectory((plan / "trajectory.csv").string());
  ASSERT_FALSE(photos.empty());
  ASSERT_FALSE(trajectory.empty());
  std::vector<int> at(viewpoints.size(), 0);
  for (std::size_t k = 0; k < photos.size(); ++k) {
    const io::PhotoRow& p = photos[k];
    if (k > 0) {
      EXPECT_GT(p.t_s, photos[k - 1].t_s) << k;
    }
    EXPECT_GE(p.t_s, trajectory.front().t_s - 1e-6);
    EXPECT_LE(p.t_s, trajectory.back().t_s + 1e-6);
    if (p.viewpoint >= 0) {
      ASSERT_LT(static_cast<std::size_t>(p.viewpoint), viewpoints.size());
      ++at[static_cast<std::size_t>(p.viewpoint)];
      // The photo is taken where the flight passes its viewpoint (the trajectory meets each one).
      EXPECT_LT((p.pose.position - viewpoints[static_cast<std::size_t>(p.viewpoint)].pose.position).norm(), 0.05) << k;
    } else {
      // Between viewpoints, a photo lies on the flight of trajectory.csv (input frame, as written
      // there) at its instant: between two samples, as they interpolate it (the schedule's
      // instants are spaced evenly, not on the samples).
      const auto after = std::find_if(trajectory.begin(), trajectory.end(),
                                      [&](const TimedPose& t) { return t.t_s >= p.t_s - 1e-9; });
      ASSERT_NE(after, trajectory.end()) << k;
      const TimedPose& b = *after;
      const TimedPose& a = after == trajectory.begin() ? b : *(after - 1);
      const double u = b.t_s > a.t_s ? (p.t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
      const Vec3 at_t = a.pose.position + u * (b.pose.position - a.pose.position);
      EXPECT_LT((at_t - p.pose.position).norm(), 1e-3) << k;
    }
  }
  for (std::size_t v = 0; v < at.size(); ++v) EXPECT_EQ(at[v], 1) << "viewpoint " << v;
  const nlohmann::json capture = read_json(plan / "report.json")["capture"];
  EXPECT_EQ(capture["photos"].get<std::size_t>(), photos.size());
  EXPECT_EQ(capture["at_viewpoints"].get<std::size_t>(), viewpoints.size());
  EXPECT_LE(capture["max_photos_in_1_s"].get<double>(), 2.0);
  EXPECT_GT(capture["seen_from_at_least_percent"]["3"].get<double>(), 50.0);
}

// `fcplan eval CLOUD --photos` gives the report's capture figures for the plan's photos, and --views
// asks for more photos per point: the share covered can only fall.
TEST(PhotosCsv, EvalPhotosGivesTheReportsCaptureFigures) {
  const fs::path dir = test::temp_dir("photos-eval");
  const fs::path plan = plan_cylinder(dir);
  const nlohmann::json report = read_json(plan / "report.json")["capture"];
  const std::string photos = (plan / "photos.csv").string(), cloud = (dir / "c.xyz").string();
  const CliRun one = run("eval " + cloud + " --photos " + photos + " --json");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto j = nlohmann::json::parse(one.output.substr(one.output.find('{')))["capture"];
  EXPECT_EQ(j["photos"], report["photos"]);
  for (const char* k : {"1", "2", "3"})
    EXPECT_NEAR(j["seen_from_at_least_percent"][k].get<double>(), report["seen_from_at_least_percent"][k].get<double>(),
                1e-6)
        << k;
  EXPECT_NEAR(j["covered_percent"].get<double>(), report["covered_percent"].get<double>(), 1e-6);
  const CliRun three = run("eval " + cloud + " --photos " + photos + " --views 3 --json");
  ASSERT_EQ(three.exit_code, 0) << three.output;
  const auto k3 = nlohmann::json::parse(three.output.substr(three.output.find('{')))["capture"];
  EXPECT_EQ(k3["min_views"].get<int>(), 3);
  EXPECT_LE(k3["covered_percent"].get<double>(), k3["seen_from_at_least_percent"]["3"].get<double>() + 1e-9);
  EXPECT_LE(k3["covered_percent"].get<double>(), j["covered_percent"].get<double>() + 1e-9);
  // Nothing to evaluate, and a bad K, are told.
  EXPECT_EQ(run("eval " + cloud).exit_code, 2);
  EXPECT_NE(run("eval " + cloud + " --photos " + photos + " --views 0").exit_code, 0);
}

}  // namespace
}  // namespace fcplan
