// The coverage metric's fast path (eval::CoverageModel behind seen_mask / first_seen_times /
// evaluate) against the plain shared model `sees`, on worlds whose answers are known.
#include <gtest/gtest.h>

#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_support.hpp"
#include "fcplan/core/camera.hpp"
#include "fcplan/eval/coverage_model.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/geometry/visibility.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace fcplan::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Uniform in [lo, hi) from the generator's raw bits (portable, unlike std::uniform_real_distribution).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Pose looking_at(const Vec3& eye, const Vec3& target) {
  Pose p;
  p.position = eye;
  look_at(eye, target, p.pitch_rad, p.yaw_rad);
  return p;
}

PlannerConfig config_with_range(double range_m) {
  PlannerConfig c = test::paper_config();
  c.camera.max_range_m = range_m;
  return c;
}

TEST(Coverage, WallHidesThePointBehindItNotTheOneBeside) {
  // A wall x = 5 (|y|, |z| <= 2, 0.1 m spacing) between the camera at the origin and a point at
  // x = 8; a second point at x = 8 beside the wall, inside the frustum.
  std::vector<Vec3> cloud;
  for (double y = -2; y <= 2.001; y += 0.1)
    for (double z = -2; z <= 2.001; z += 0.1) cloud.emplace_back(5.0, y, z);
  const std::size_t behind = cloud.size(), beside = behind + 1;
  cloud.emplace_back(8.0, 0.0, 0.0);
  cloud.emplace_back(8.0, 4.5, 0.0);
  const std::vector<char> seen = seen_mask(cloud, {looking_at(Vec3::Zero(), Vec3(8, 0, 0))}, config_with_range(11));
  EXPECT_EQ(seen[behind], 0);
  EXPECT_EQ(seen[beside], 1);
  EXPECT_EQ(seen[0], 1);  // a wall corner: not hidden by the wall it lies on
  // From behind the wall, the point at x = 8 is in plain view.
  const std::vector<char> back = seen_mask(cloud, {looking_at(Vec3(12, 0, 0), Vec3(8, 0, 0))}, config_with_range(11));
  EXPECT_EQ(back[behind], 1);
}

TEST(Coverage, JustInsideAndJustOutsideEachFrustumPlaneAndTheRange) {
  CameraConfig cc;  // 75 x 55 deg
  cc.max_range_m = 11.0;
  const double th = std::tan(deg2rad(cc.hfov() / 2)), tv = std::tan(deg2rad(cc.vfov() / 2));
  // A camera at (1, 2, 3) looking along +x; test points at depth 5, each on its own ray.
  const Vec3 eye(1, 2, 3);
  std::vector<Vec3> cloud;
  std::vector<char> expect;
  for (double f : {0.999, 1.001}) {
    const bool in = f < 1.0;
    for (double s : {-1.0, 1.0}) {
      cloud.push_back(eye + Vec3(5, s * 5 * th * f, 0));  // left / right planes
      cloud.push_back(eye + Vec3(5, 0, s * 5 * tv * f));  // top / bottom planes
      expect.insert(expect.end(), {in, in});
    }
    cloud.push_back(eye + Vec3(11.0 * f, 0, 0));  // the range, on the axis and off it
    cloud.push_back(eye + Vec3(1.0, 0.5, -0.3).normalized() * 11.0 * f);
    expect.insert(expect.end(), {in, in});
    cloud.push_back(eye + Vec3(-5, 0, 0));  // behind the camera
    expect.push_back(false);
  }
  PlannerConfig config = test::paper_config();
  config.camera = cc;
  Pose pose;
  pose.position = eye;
  const std::vector<char> seen = seen_mask(cloud, {pose}, config);
  for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(seen[i], expect[i]) << "point " << i;
  // The same with the camera turned and pitched: the planes move with it.
  Pose turned = looking_at(eye, eye + Vec3(1, 1, 1));
  const CameraFrame fr = CameraFrame::of(turned.pitch_rad, turned.yaw_rad);
  std::vector<Vec3> rotated;
  for (const Vec3& p : cloud) {
    const Vec3 d = p - eye;
    rotated.push_back(eye + d.x() * fr.forward + d.y() * fr.left + d.z() * fr.up);
  }
  const std::vector<char> seen_turned = seen_mask(rotated, {turned}, config);
  for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_EQ(seen_turned[i], expect[i]) << "point " << i;
}

// A small random world: two tubes and a box, and poses around it, mostly looking at it.
struct World {
  std::vector<Vec3> cloud;
  std::vector<Pose> poses;
};

World random_world(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  World w;
  auto rnd = [&](double lo, double hi) { return uniform(rng, lo, hi); };
  std::vector<scenes::Tube> tubes;
  for (int i = 0; i < 2; ++i)
    tubes.push_back({Vec3(rnd(-4, 4), rnd(-4, 4), rnd(-2, 2)), Vec3(rnd(-4, 4), rnd(-4, 4), rnd(-2, 2)), rnd(0.5, 1.5)});
  w.cloud = scenes::sample_tubes(tubes, 0.3);
  scenes::add_box_surface({Vec3(rnd(-3, 0), rnd(-3, 0), -1), Vec3(rnd(1, 3), rnd(1, 3), 2)}, 0.3, w.cloud);
  for (int k = 0; k < 40; ++k) {
    const double a = rnd(0, 2 * std::numbers::pi), r = rnd(4, 12);
    const Vec3 eye(r * std::cos(a), r * std::sin(a), rnd(-4, 4));
    const Vec3 target = w.cloud[static_cast<std::size_t>(rng() % w.cloud.size())] + Vec3(rnd(-2, 2), rnd(-2, 2), rnd(-2, 2));
    w.poses.push_back(looking_at(eye, target));
  }
  return w;
}

TEST(Coverage, FastPathMatchesBruteForceOnRandomWorlds) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const World w = random_world(seed);
    const PlannerConfig config = config_with_range(8.0);
    const Camera camera(config.camera);
    const VoxelGrid occ = occupancy_grid(w.cloud, *config.eval.voxel_m);
    // Oracle: every point x every pose with the plain check.
    std::vector<int> first(w.cloud.size(), -1);
    std::size_t seen_pairs = 0;
    for (std::size_t k = 0; k < w.poses.size(); ++k) {
      const CameraFrame f = CameraFrame::of(w.poses[k].pitch_rad, w.poses[k].yaw_rad);
      for (std::size_t i = 0; i < w.cloud.size(); ++i)
        if (sees(camera, f, w.poses[k].position, occ, w.cloud[i])) {
          ++seen_pairs;
          if (first[i] < 0) first[i] = static_cast<int>(k);
        }
    }
    const CoverageModel model(w.cloud, config.camera, *config.eval.voxel_m);
    EXPECT_EQ(model.first_seeing_pose(w.poses), first) << "seed " << seed;
    std::size_t fast_pairs = 0;
    for (const Pose& p : w.poses) fast_pairs += model.visible_from(p).size();
    EXPECT_EQ(fast_pairs, seen_pairs);
    // The world is neither trivially seen nor trivially hidden.
    const auto n_seen = std::count_if(first.begin(), first.end(), [](int f) { return f >= 0; });
    EXPECT_GT(n_seen, static_cast<long>(w.cloud.size() / 4));
    EXPECT_LT(n_seen, static_cast<long>(w.cloud.size()));
    // first_seen_times: pose k at t = 0.5 k, every 1.0 s takes the even poses.
    std::vector<TimedPose> traj;
    for (std::size_t k = 0; k < w.poses.size(); ++k) traj.push_back({0.5 * static_cast<double>(k), w.poses[k]});
    std::vector<Pose> even;
    for (std::size_t k = 0; k < w.poses.size(); k += 2) even.push_back(w.poses[k]);
    const std::vector<int> first_even = model.first_seeing_pose(even);
    const std::vector<double> times = first_seen_times(w.cloud, traj, config);
    for (std::size_t i = 0; i < w.cloud.size(); ++i) {
      const double expect = first_even[i] < 0 ? std::numeric_limits<double>::infinity() : 1.0 * first_even[i];
      ASSERT_EQ(times[i], expect) << "point " << i;
    }
  }
}

TEST(Coverage, SameResultOnOneThreadAndOnAll) {
  const World w = random_world(9);
  const PlannerConfig config = config_with_range(8.0);
  const std::vector<char> all = seen_mask(w.cloud, w.poses, config);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(seen_mask(w.cloud, w.poses, config), all);
}

TEST(Coverage, NoPosesSeeNothing) {
  const World w = random_world(4);
  const std::vector<char> seen = seen_mask(w.cloud, {}, test::paper_config());
  ASSERT_EQ(seen.size(), w.cloud.size());
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 0);
  const std::vector<double> t = first_seen_times(w.cloud, {}, test::paper_config());
  EXPECT_TRUE(std::all_of(t.begin(), t.end(), [](double x) { return std::isinf(x); }));
}

TEST(Coverage, PosesWithNaNAreSkipped) {
  const World w = random_world(5);
  const PlannerConfig config = config_with_range(8.0);
  std::vector<Pose> with_nan = w.poses;
  with_nan[3].position.x() = kNaN;
  with_nan[7].yaw_rad = kNaN;
  with_nan[8].pitch_rad = std::numeric_limits<double>::infinity();
  std::vector<Pose> without;
  for (std::size_t k = 0; k < w.poses.size(); ++k)
    if (k != 3 && k != 7 && k != 8) without.push_back(w.poses[k]);
  EXPECT_EQ(seen_mask(w.cloud, with_nan, config), seen_mask(w.cloud, without, config));
  const Metrics m = evaluate(w.cloud, {}, with_nan, config);
  EXPECT_EQ(m.skipped_poses, 3u);
  ASSERT_TRUE(m.viewpoint_coverage.has_value());
  EXPECT_GT(*m.viewpoint_coverage, 0.0);
}

}  // namespace
}  // namespace fcplan::eval
