// A cloud far from the origin, as a survey in UTM coordinates is, gives the same plan as the same
// cloud near it, moved (issue 23, item 5). The reader takes the offset out again, which leaves the
// local coordinates a few 1e-11 m from the original's; every decision downstream must be immune
// to that, so the viewpoints and the coverage path agree. The trajectory comes from an iterative
// optimiser that such differences steer to a nearby end point: it is checked loosely.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/plan_files.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {
namespace fs = std::filesystem;

const Vec3 kShift(500000.0, 4000000.0, 0.0);

struct Plan {
  std::vector<io::ViewpointRow> viewpoints;
  std::vector<Waypoint> path;
  double path_length_m = 0.0;
  double execution_time_s = 0.0;
};

Plan plan(const std::string& cloud, const std::string& args, const fs::path& out) {
  // No coverage evaluation and no page: what is compared is the plan, and the evaluation of the
  // same viewpoints and trajectory would only repeat it (about a third of each run).
  const test::CliRun r = test::run_cli("plan " + cloud + " " + args + " --no-eval --no-view --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  Plan p;
  if (r.exit_code != 0) return p;
  p.viewpoints = io::read_viewpoints_csv((out / "viewpoints.csv").string());
  p.path = io::read_path_csv((out / "path.csv").string());
  std::ifstream in(out / "report.json");
  const auto report = nlohmann::json::parse(in);
  p.path_length_m = report.at("planning").at("path_length_m").get<double>();
  p.execution_time_s = report.at("trajectory").at("execution_time_s").get<double>();
  return p;
}

std::string vec(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
  return s.str();
}

void expect_same_plan(const Plan& a, const Plan& b) {
  ASSERT_EQ(a.viewpoints.size(), b.viewpoints.size());
  for (std::size_t i = 0; i < a.viewpoints.size(); ++i) {
    const Pose& p = a.viewpoints[i].pose;
    const Pose& q = b.viewpoints[i].pose;
    EXPECT_LT((q.position - kShift - p.position).norm(), 1e-3) << "viewpoint " << i;
    EXPECT_NEAR(q.yaw_rad, p.yaw_rad, 1e-4) << "viewpoint " << i;
    EXPECT_NEAR(q.pitch_rad, p.pitch_rad, 1e-4) << "viewpoint " << i;
  }
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i)
    EXPECT_LT((b.path[i].pose.position - kShift - a.path[i].pose.position).norm(), 1e-3) << "waypoint " << i;
  EXPECT_NEAR(a.path_length_m, b.path_length_m, 1e-3);
  EXPECT_NEAR(a.execution_time_s, b.execution_time_s, 0.05 * a.execution_time_s);
}

// A demo scene written twice: at its own coordinates (rounded to float, so the file holds them
// exactly) and moved by kShift (double); planned from each file as `fcplan demo` plans it.
void check_scene(const scenes::SyntheticScene& scene) {
  const fs::path d = test::temp_dir("shift-" + scene.name);
  std::vector<Vec3> here, far;
  for (const Vec3& p : scene.points) {
    here.push_back(p.cast<float>().cast<double>());
    far.push_back(here.back() + kShift);
  }
  io::write_ply_points((d / "here.ply").string(), here);
  io::write_ply_points((d / "far.ply").string(), far);
  const Vec3 start = scene.start_m.cast<float>().cast<double>();
  std::string common = " --set scene.has_ground=" + std::string(scene.has_ground ? "true" : "false");
  if (scene.has_ground) {
    std::ostringstream z;
    z.precision(17);
    z << scene.ground_z_m;
    common += " --set scene.ground_z_m=" + z.str();
  }
  const Plan a = plan((d / "here.ply").string(), common + " --set scene.start_m=" + vec(start), d / "here");
  const Plan b = plan((d / "far.ply").string(), common + " --set scene.start_m=" + vec(start + kShift), d / "far");
  SCOPED_TRACE(scene.name);
  expect_same_plan(a, b);
}

// Canopy and lattice_tower take two minutes together under the sanitizers: they run in `make
// test-full`, which sets FCPLAN_TEST_FULL=1.
bool in_full_run() {
  const char* full = std::getenv("FCPLAN_TEST_FULL");
  return full && std::string(full) == "1";
}

TEST(ShiftInvariance, BoxGirder) { check_scene(scenes::box_girder()); }
TEST(ShiftInvariance, Tower) { check_scene(scenes::tower()); }
TEST(ShiftInvariance, Canopy) {
  if (!in_full_run()) GTEST_SKIP() << "NOT RUN: runs in make test-full (FCPLAN_TEST_FULL=1)";
  check_scene(scenes::canopy());
}
TEST(ShiftInvariance, LatticeTower) {
  if (!in_full_run()) GTEST_SKIP() << "NOT RUN: runs in make test-full (FCPLAN_TEST_FULL=1)";
  check_scene(scenes::lattice_tower());
}

// Pipe without a preset, everything derived from the cloud (the issue's own case: 174 viewpoints
// and 1313 m here, 179 and 1368 m moved, before the ties were made frame-independent).
TEST(ShiftInvariance, PipeWithoutPreset) {
  if (!test::require_shared("scenes/pipe.pcd")) return;
  const fs::path d = test::temp_dir("shift-pipe");
  const io::CloudReadResult pipe = io::read_cloud((test::shared_dir() / "scenes/pipe.pcd").string());
  std::vector<Vec3> far;
  for (const Vec3& p : pipe.cloud.points) far.push_back(p + pipe.cloud.offset_m + kShift);
  io::write_ply_points((d / "far.ply").string(), far);
  const Plan a = plan((test::shared_dir() / "scenes/pipe.pcd").string(), "", d / "here");
  const Plan b = plan((d / "far.ply").string(), "", d / "far");
  expect_same_plan(a, b);
}

}  // namespace
}  // namespace fcplan
