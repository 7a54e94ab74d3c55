// The 5-million-point case of issue 9 ("bounded memory and a time that the benchmark reports"),
// run by `make test-full` (scripts/test_full.sh) and `make bench` (scripts/bench.py), not by the
// quick suite: it takes minutes. The benchmark scene MBS (mbs_full.pcd, 75,620 points) is densified
// to 5,000,000 points by jittered resampling of its surface, written as a binary PCD, and planned
// by `fcplan plan` with the MBS preset in a child process, so reading is measured too. The child's
// peak resident memory (wait4's ru_maxrss) and the wall time are printed, and written as JSON to
// $FCPLAN_FULL_SCALE_JSON when set (bench.py puts them into docs/benchmark.md).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/normals.hpp"
#include "fcplan/geometry/point_spacing.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {
namespace fs = std::filesystem;

constexpr std::size_t kPoints = 5'000'000;

// A double in [-1, 1) from one draw: a hand-rolled mapping, the same on every platform.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0; }

// `count` points on the surface of `base`: every base point in turn (round robin) spawns a point
// jittered within one point spacing in its tangent plane (PCA normal), so the new points fill the
// gaps between neighbours instead of thickening the surface.
std::vector<Vec3> densify(const std::vector<Vec3>& base, std::size_t count, std::uint64_t seed) {
  const double spacing = median_spacing(base);
  const std::vector<Vec3> normals = pca_normals(KdTree(base), 10);
  std::mt19937_64 rng(seed);
  std::vector<Vec3> out;
  out.reserve(count);
  out.insert(out.end(), base.begin(), base.end());
  for (std::size_t i = 0; out.size() < count; i = (i + 1) % base.size()) {
    const Vec3& n = normals[i];
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    out.push_back(base[i] + spacing * (unit(rng) * u + unit(rng) * v));
  }
  return out;
}

struct ChildRun {
  int exit_code = -1;
  double wall_s = 0.0;
  double peak_rss_mb = 0.0;  // the child's ru_maxrss
};

// Runs the command line with `args` in a child process; its peak memory comes from wait4.
ChildRun run_cli(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string cli = test::cli();
  argv.push_back(cli.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ChildRun r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (pid < 0) return r;
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
  return r;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(FullScale, FiveMillionPointsPlanInBoundedMemory) {
  const char* asked = std::getenv("FCPLAN_FULL_SCALE");
  if (!asked || std::string(asked) != "1")
    GTEST_SKIP() << "NOT RUN: the 5-million-point case takes minutes and runs only when asked for: "
                    "FCPLAN_FULL_SCALE=1 (make test-full and make bench set it)";
  if (!test::require_shared("scenes/mbs_full.pcd")) return;
  const fs::path dir = test::temp_dir("full-scale");
  const fs::path cloud = dir / "mbs_5m.pcd", out = dir / "plan";
  {
    const auto base = io::read_cloud((test::shared_dir() / "scenes/mbs_full.pcd").string()).cloud.points;
    const auto dense = densify(base, kPoints, 1);
    ASSERT_EQ(dense.size(), kPoints);
    io::write_pcd(cloud.string(), dense);  // binary, x y z as float: 60 MB
  }
  const ChildRun r = run_cli({"-q", "plan", cloud.string(), "-c", (test::source_dir() / "configs/mbs.yaml").string(),
                              "--out", out.string(), "--no-view"});
  ASSERT_EQ(r.exit_code, 0) << "fcplan plan failed on the 5-million-point cloud";
  const auto report = read_json(out / "report.json");
  EXPECT_EQ(report["counts"]["points"].get<std::size_t>(), kPoints);
  const auto vps = report["counts"]["viewpoints"].get<int>();
  EXPECT_GT(vps, 50);
  const auto& m = report["metrics"];
  std::printf("FullScale: %zu points, wall %.1f s, peak RSS %.0f MB, %d viewpoints, viewpoint coverage %s %%, "
              "trajectory coverage %s %%\n",
              kPoints, r.wall_s, r.peak_rss_mb, vps, m.value("viewpoint_coverage", nlohmann::json()).dump().c_str(),
              m.value("trajectory_coverage", nlohmann::json()).dump().c_str());
  std::printf("FullScale: timings_ms %s\n", report["timings_ms"].dump().c_str());
  if (const char* json_out = std::getenv("FCPLAN_FULL_SCALE_JSON")) {
    std::ofstream(json_out) << nlohmann::json{{"points", kPoints},       {"wall_s", r.wall_s},
                                              {"peak_rss_mb", r.peak_rss_mb}, {"report", report}}
                                   .dump(1);
  }
  // The bound: the cloud itself is 120 MB as double; the stages keep a few copies and per-point
  // arrays of it (reader, kd-tree, visibility, evaluation), and the rest (grids, viewpoints) is sized
  // by the scene, not the point count: 553 MB measured here (MBS preset). 2 GB leaves room and still
  // fails on a per-point blow-up (a per-point visibility table over candidates, or a grid at point
  // spacing, would take several GB).
  EXPECT_LT(r.peak_rss_mb, 2048.0) << "peak memory of the 5-million-point plan";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fcplan
