// The bad-input table of `fcplan plan` end to end (docs/input.md, "Whole clouds and settings"): each
// row gives a plan or an error that names the problem and what to do, never a crash or a hang, and
// a failed run leaves no output folder behind.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/io/plan_files.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
CliRun run(const std::string& args) { return test::run_cli(args); }

void write_xyz(const fs::path& path, const std::vector<Vec3>& points) {
  std::ofstream out(path);
  out.precision(12);
  for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
}

// An open cylinder of radius 1.5 m, 16 m tall, points 0.25 m apart, moved by `shift`, scaled by `scale`.
std::vector<Vec3> cylinder(const Vec3& shift = Vec3::Zero(), double scale = 1.0) {
  std::vector<Vec3> out;
  for (int a = 0; a < 60; ++a)
    for (int z = 0; z < 65; ++z) {
      const double t = 2.0 * M_PI * a / 60.0;
      out.push_back(scale * Vec3(1.5 * std::cos(t), 1.5 * std::sin(t), 0.25 * z) + shift);
    }
  return out;
}

struct Row {
  const char* name;
  std::function<std::vector<Vec3>()> cloud;
  std::string flags;
  int exit_code;           // 0: a plan
  const char* message;     // what the output must say ("" for a plan)
};

class PlanBadInput : public ::testing::TestWithParam<Row> {};

TEST_P(PlanBadInput, PlansOrNamesTheProblem) {
  const Row& row = GetParam();
  const fs::path dir = test::temp_dir(std::string("plan-bad-") + row.name);
  const fs::path cloud = dir / "cloud.xyz", out = dir / "plan";
  write_xyz(cloud, row.cloud());
  const CliRun r = run("plan " + cloud.string() + " --out " + out.string() + " --no-view " + row.flags);
  EXPECT_EQ(r.exit_code, row.exit_code) << r.output;
  EXPECT_NE(r.output.find(row.message), std::string::npos) << "expected \"" << row.message << "\" in:\n" << r.output;
  if (row.exit_code == 0) {
    EXPECT_TRUE(fs::exists(out / "report.json"));
    EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  } else {
    EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave " << out;
  }
}

std::vector<Vec3> line() {
  std::vector<Vec3> out;
  for (int i = 0; i < 300; ++i) out.emplace_back(0.1 * i, 0, 0);
  return out;
}

std::vector<Vec3> plane() {
  std::vector<Vec3> out;
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 80; ++j) out.emplace_back(0.25 * i, 0.25 * j, 0);
  return out;
}

std::vector<Vec3> two_apart() {
  std::vector<Vec3> out = cylinder();
  for (const Vec3& p : cylinder(Vec3(100, 0, 0))) out.push_back(p);
  return out;
}

INSTANTIATE_TEST_SUITE_P(
    Table, PlanBadInput,
    ::testing::Values(
        Row{"one_point", [] { return std::vector<Vec3>{Vec3(1, 2, 3)}; }, "", 3, "coincide"},
        Row{"identical", [] { return std::vector<Vec3>(100, Vec3(1, 2, 3)); }, "", 3, "coincide"},
        Row{"collinear", line, "", 0, ""},
        Row{"flat_plane", plane, "", 0, ""},
        Row{"two_structures_far_apart", two_apart, "", 0, ""},
        Row{"georeferenced", [] { return cylinder(Vec3(500000.0, 4000000.0, 0.0)); }, "", 0, ""},
        Row{"millimetres", [] { return cylinder(Vec3::Zero(), 1000.0); }, "", 2, "--scale 0.001 makes it"},
        Row{"start_inside", [] { return cylinder(); }, "--set scene.start_m=[0,0,8]", 3, "scene.start_m"},
        Row{"start_on_the_surface", [] { return cylinder(); }, "--set scene.start_m=[1.5,0,8]", 3, "scene.start_m"},
        Row{"negative_fov", [] { return cylinder(); }, "--set camera.hfov_deg=-5", 2, "camera.hfov_deg"},
        Row{"zero_range", [] { return cylinder(); }, "--set camera.max_range_m=0", 2, "camera.max_range_m"},
        Row{"nan", [] { return cylinder(); }, "--set camera.vfov_deg=nan", 2, "camera.vfov_deg"},
        Row{"unknown_key", [] { return cylinder(); }, "--set camera.hfov=75", 2, "did you mean \"camera.hfov_deg\""},
        Row{"clearance_beyond_distance", [] { return cylinder(); },
            "--set viewpoints.distance_m=2 --set viewpoints.min_clearance_m=3", 2, "viewpoints.min_clearance_m"}),
    [](const ::testing::TestParamInfo<Row>& info) { return std::string(info.param.name); });

// Georeferenced input plans as the same cloud near the origin does, with results in the input frame.
TEST(PlanBadInput, GeoreferencedResultsStayInTheInputFrame) {
  const fs::path dir = test::temp_dir("plan-geo");
  write_xyz(dir / "geo.xyz", cylinder(Vec3(500000.0, 4000000.0, 0.0)));
  const CliRun r = run("plan " + (dir / "geo.xyz").string() + " --out " + (dir / "plan").string() + " --no-view");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "plan" / "viewpoints.csv");
  std::string header, row;
  std::getline(in, header);
  int rows = 0;
  while (std::getline(in, row)) {
    double x = 0, y = 0;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf", &x, &y), 2) << row;
    EXPECT_NEAR(x, 500000.0, 15.0) << row;
    EXPECT_NEAR(y, 4000000.0, 15.0) << row;
    ++rows;
  }
  EXPECT_GT(rows, 3);
}

// A cloud whose heights are recentred (above 1e4 m): a ground given by scene.ground_z_m alone is
// in the cloud's frame, holds the viewpoints up there, and comes back as given in config.yaml.
TEST(PlanBadInput, GroundHeightAloneIsInTheCloudsFrame) {
  const fs::path dir = test::temp_dir("plan-ground-frame");
  write_xyz(dir / "high.xyz", cylinder(Vec3(0, 0, 20000)));
  const CliRun r = run("plan " + (dir / "high.xyz").string() + " --out " + (dir / "plan").string() +
                       " --set scene.ground_z_m=20004 --no-trajectory --no-view");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream config(dir / "plan" / "config.yaml");
  const std::string text((std::istreambuf_iterator<char>(config)), {});
  EXPECT_NE(text.find("has_ground: true"), std::string::npos) << text;
  EXPECT_NE(text.find("ground_z_m: 20004\n"), std::string::npos) << text;
  for (const auto& v : io::read_viewpoints_csv((dir / "plan" / "viewpoints.csv").string()))
    EXPECT_GE(v.pose.position.z(), 20004 + 1.5 - 1e-6);
}

// A CSV without a z column is named with its line.
TEST(PlanBadInput, CsvMissingAColumn) {
  const fs::path dir = test::temp_dir("plan-csv");
  std::ofstream(dir / "a.csv") << "x,y\n1,2\n3,4\n";
  const CliRun r = run("plan " + (dir / "a.csv").string() + " --out " + (dir / "plan").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a.csv:1:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "plan"));
}

// A bad command line exits 2 with one line saying what is wrong, as bad input does (CLI11's own
// exit codes are 105-109, and its range check printed the whole range of double).
TEST(PlanBadInput, BadCommandLinesExitTwoWithOneLine) {
  const fs::path dir = test::temp_dir("plan-cli");
  write_xyz(dir / "c.xyz", cylinder());
  const struct {
    std::string args, says;
  } cases[] = {
      {"plan " + (dir / "missing.pcd").string(), "File does not exist"},
      {"plan " + (dir / "c.xyz").string() + " --scale 0", "--scale: must be a number above 0, got 0"},
      {"plan " + (dir / "c.xyz").string() + " --threads -1", "--threads: must be a whole number of 0 or more, got -1"},
      {"plan", "cloud is required"},
      {"frobnicate", "unknown command \"frobnicate\"; the commands are plan"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << ": " << r.output;
    EXPECT_LT(r.output.size(), 300u) << c.args << ": " << r.output;
  }
  EXPECT_EQ(run("plan --help").exit_code, 0);
  EXPECT_EQ(run("--version").exit_code, 0);
  // A time limit takes fractions of a second.
  std::ofstream(dir / "t.tsp") << "NAME: t\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EUC_2D\nNODE_COORD_SECTION\n"
                                  "1 0 0\n2 0 1\n3 1 1\n4 1 0\nEOF\n";
  const CliRun tsp = run("tsp " + (dir / "t.tsp").string() + " --time-limit 0.5");
  EXPECT_EQ(tsp.exit_code, 0) << tsp.output;
}

// Settings under which nothing can be planned are named before the work: a viewpoint distance
// beyond the camera's range, a drone radius beyond the viewpoint distance, a start far from the
// structure (here 5,000 km: a start in another frame).
TEST(PlanBadInput, HopelessSettingsAreNamed) {
  const fs::path dir = test::temp_dir("plan-hopeless");
  write_xyz(dir / "c.xyz", cylinder());
  const std::string plan = "plan " + (dir / "c.xyz").string() + " --out " + (dir / "plan").string() + " --set ";
  const struct {
    std::string set, says;
  } cases[] = {
      {"viewpoints.distance_m=50", "viewpoints.distance_m = 50 is too far for camera.max_range_m = 11"},
      {"scene.drone_radius_m=9", "every viewpoint would lie within the drone's inflation"},
      {"scene.start_m=[3000000,0,0]", "km from the structure"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(plan + c.set);
    EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.set << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "plan"));
  // Beyond the range but within reach of the repair rounds' nearer poses (0.45 D): planned.
  const CliRun near = run(plan + "viewpoints.distance_m=14 --set viewpoints.min_clearance_m=2 --no-trajectory --no-view");
  EXPECT_EQ(near.exit_code, 0) << near.output;
}

}  // namespace
}  // namespace fcplan
