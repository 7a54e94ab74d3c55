// Micro-benchmarks of the coverage metric's inner loops: voxel traversal, line of sight, the
// visibility of one pose, kd-tree queries, and a whole reference evaluation (when ../shared is there).
// Run: build/bench/fcplan_micro --benchmark_filter=... (the machine is shared: compare medians).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "fcplan/eval/coverage_model.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/sight_walk.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/visibility.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace {

using namespace fcplan;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// The synthetic tower at 0.1 m spacing (~1e5 points), built once.
const std::vector<Vec3>& tower() {
  static const std::vector<Vec3> pts = [] {
    scenes::SceneOptions o;
    o.spacing_m = 0.1;
    return scenes::tower(o).points;
  }();
  return pts;
}

// Eyes 6-10 m from the tower's axis, looking at a random point of it.
std::vector<Pose> poses_around(std::size_t n) {
  std::mt19937_64 rng(5);
  const auto& pts = tower();
  const Aabb box = bounds_of(pts);
  std::vector<Pose> out(n);
  for (Pose& p : out) {
    const double a = uniform(rng, 0, 6.283), r = uniform(rng, 6, 10);
    p.position = Vec3(r * std::cos(a), r * std::sin(a), uniform(rng, box.min.z(), box.max.z()));
    look_at(p.position, pts[rng() % pts.size()], p.pitch_rad, p.yaw_rad);
  }
  return out;
}

void BM_VoxelTraversal10m(benchmark::State& state) {
  const VoxelGrid occ = occupancy_grid(tower(), 0.2);
  std::mt19937_64 rng(1);
  std::size_t voxels = 0;
  for (auto _ : state) {
    const Vec3 a(uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, 0, 10));
    const Vec3 d = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized() * 10.0;
    traverse_segment(occ, a, Vec3(a + d), [&](const Index3& v) {
      voxels += occ.get(v);
      return true;
    });
  }
  benchmark::DoNotOptimize(voxels);
}
BENCHMARK(BM_VoxelTraversal10m);

void BM_LineOfSight(benchmark::State& state) {
  const auto& pts = tower();
  const SparseOccupancy occ = SparseOccupancy::of_points(pts, 0.2);
  const std::vector<Pose> poses = poses_around(64);
  std::mt19937_64 rng(2);
  std::size_t seen = 0;
  for (auto _ : state) seen += line_of_sight_from_target(occ, poses[rng() % poses.size()].position, pts[rng() % pts.size()]);
  benchmark::DoNotOptimize(seen);
}
BENCHMARK(BM_LineOfSight);

void BM_VisibilityOfOnePose(benchmark::State& state) {
  CameraConfig camera;
  camera.max_range_m = 11.0;
  const eval::CoverageModel model(tower(), camera, 0.2);
  const std::vector<Pose> poses = poses_around(16);
  std::size_t i = 0, seen = 0;
  for (auto _ : state) seen += model.visible_from(poses[i++ % poses.size()]).size();
  state.counters["points_seen"] = benchmark::Counter(static_cast<double>(seen), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_VisibilityOfOnePose)->Unit(benchmark::kMicrosecond);

void BM_KdTreeNearest(benchmark::State& state) {
  const KdTree tree(tower());
  std::mt19937_64 rng(3);
  double sum = 0;
  for (auto _ : state) sum += tree.nearest(Vec3(uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, 0, 20))).distance_sq;
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_KdTreeNearest);

void BM_KdTreeRadius2m(benchmark::State& state) {
  const KdTree tree(tower());
  const auto& pts = tower();
  std::mt19937_64 rng(4);
  std::size_t n = 0;
  for (auto _ : state) n += tree.radius(pts[rng() % pts.size()], 2.0).size();
  benchmark::DoNotOptimize(n);
}
BENCHMARK(BM_KdTreeRadius2m)->Unit(benchmark::kMicrosecond);

// The headline figure: the whole metric on the Pipe reference trajectory (reading excluded).
void BM_EvaluatePipeReference(benchmark::State& state) {
  const std::filesystem::path shared = FCPLAN_SHARED_DIR;
  if (!std::filesystem::exists(shared / "scenes/pipe.pcd")) {
    state.SkipWithError("../shared/scenes/pipe.pcd is missing");
    return;
  }
  const auto cloud = io::read_cloud((shared / "scenes/pipe.pcd").string()).cloud.points;
  const auto traj = io::read_any_trajectory((shared / "reference/fc-planner/pipe_trajectory.txt").string());
  PlannerConfig config;  // the defaults are configs/pipe.yaml's camera and drone radius
  config.eval.voxel_m = 0.2;  // the metric's grid
  for (auto _ : state) benchmark::DoNotOptimize(eval::evaluate(cloud, traj, {}, config));
}
BENCHMARK(BM_EvaluatePipeReference)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
