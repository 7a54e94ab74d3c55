// Closer looks (issue 23): a channel between two walls, too narrow for the repair's usual poses,
// whose deep middle only a pose nearer than 0.45 D, or more oblique than 30 degrees, sees. Without the closer looks no pose the
// repair tries sees a point there, although an admissible pose does (the unseen reason not_chosen);
// with them one is found, within the channel. And on the whole stage, the deep middle is seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "fcplan/core/angles.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/viewpoints/lazy_cover.hpp"
#include "fcplan/viewpoints/uncovered.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"
#include "viewpoint_test_support.hpp"

namespace fcplan {
namespace {

// Two walls 16 m long, 1 m thick and 6 m tall, 2.5 m apart, on the ground; D = 4 m, clearance
// 1 m, viewpoints at least 1.5 m above the ground, a 6 m camera range. Across the channel, a pose
// along a wall's normal at the repair's nearest, 0.45 D (1.8 m), is 0.7 m from the other wall;
// tilted 30 degrees, 0.94 m: too close, as are the usual poses farther out; behind the wall, the
// wall hides it. Halfway between 0.45 D and the clearance, 1.425 m, leaves 1.075 m to the other
// wall; 60 degrees off the normal along the channel at 0.7 D, 1.1 m. Sampled at 0.15 m, finer than the metric's 0.2 m voxels, so that no line of sight passes
// through a wall.
struct Channel {
  std::vector<Vec3> points;
  std::size_t first_of_b = 0;  // the points of wall A, then those of wall B
  Channel() {
    scenes::add_box_surface({Vec3(-8, -2.25, 0), Vec3(8, -1.25, 6)}, 0.15, points);
    first_of_b = points.size();
    scenes::add_box_surface({Vec3(-8, 1.25, 0), Vec3(8, 2.25, 6)}, 0.15, points);
  }
  // The inner faces' middle, 3 m and more below the top.
  static bool deep_middle(const Vec3& p) {
    return std::abs(std::abs(p.y()) - 1.25) < 1e-6 && std::abs(p.x()) < 2.0 && p.z() > 1.5 && p.z() < 3.0;
  }
  // A skeleton for each wall in its mid-plane: behind each point, its projection onto the plane,
  // so that the sampling rays leave the long faces along their normals (as a skeleton does far
  // from a wall's edges) and the internal space stays inside the walls.
  DecompositionResult decomposition() const {
    DecompositionResult r;
    Decomposition& d = r.decomposition;
    d.subspace_count = 2;
    d.oriented.assign(2, {});
    d.allocated.assign(2, {});
    d.subspace_of_point.assign(points.size(), 0);
    std::map<std::tuple<int, long, long>, int> behind;  // (wall, x, z) in 1 cm -> oriented point
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int s = i < first_of_b ? 0 : 1;
      const Vec3 q(points[i].x(), s == 0 ? -1.75 : 1.75, points[i].z());
      const auto key = std::make_tuple(s, std::lround(100 * q.x()), std::lround(100 * q.z()));
      auto [it, fresh] = behind.emplace(key, static_cast<int>(d.oriented[s].size()));
      if (fresh) {
        d.oriented[s].push_back({q, Vec3::UnitX()});
        d.allocated[s].emplace_back();
      }
      d.subspace_of_point[i] = s;
      d.allocated[s][it->second].push_back(static_cast<int>(i));
    }
    return r;
  }
};

PlannerConfig channel_config(bool closer_looks) {
  PlannerConfig c = test::paper_config();
  c.scene.start_m = Vec3(0, -12, 2);
  c.scene.has_ground = true;
  c.scene.map_resolution_m = 0.25;
  c.viewpoints.distance_m = 4.0;
  c.viewpoints.min_clearance_m = 1.0;
  c.camera.max_range_m = 6.0;
  c.viewpoints.coverage_target = 1.0;  // the deep middle is a small share: cover all that can be
  c.viewpoints.advanced.closer_looks = closer_looks;
  return c;
}

struct Outcome {
  ViewpointResult result;
  std::vector<char> seen;  // per point, by the metric
  std::size_t middle = 0, middle_seen = 0;
};

Outcome plan_channel(const Channel& w, const DecompositionResult& d, bool closer_looks) {
  const PlannerConfig config = channel_config(closer_looks);
  SurfaceCloud cloud;
  cloud.points = w.points;
  Outcome o;
  o.result = generate_viewpoints(cloud, d, config);
  std::vector<Pose> poses;
  for (const Viewpoint& v : o.result.viewpoints) poses.push_back(v.pose);
  test::viewpoint_coverage(w.points, poses, config, &o.seen);
  for (std::size_t i = 0; i < w.points.size(); ++i)
    if (Channel::deep_middle(w.points[i])) {
      ++o.middle;
      o.middle_seen += o.seen[i];
    }
  return o;
}

// The repair's attempt at the unit of the deep middle's centre on wall A, its sampling ray along
// the normal (as a skeleton in the wall gives it).
TEST(CloserLooks, ARepairAttemptInANarrowChannelFindsAPoseOnlyWithThem) {
  const Channel w;
  const PlannerConfig config = channel_config(true);
  const ViewpointStageConfig vpc(config);
  VoxelMap map = build_volumetric_map(w.points, vpc);
  mark_enclosed_space(map, config.scene.flight_floor_m());
  const SurfaceUnits units(w.points, map.occupied);
  const SparseOccupancy occlusion = SparseOccupancy::of_points(w.points, *config.eval.voxel_m);
  const Camera camera(config.camera);
  const VisibilityModel visibility(w.points, units, occlusion, camera, *config.viewpoints.min_clearance_m);
  const SafetyModel safety(map, units, w.points, vpc);
  const Vec3 centre(0, -1.25, 2.25);
  std::uint32_t u = 0;
  for (std::uint32_t k = 0; k < units.size(); ++k)
    if ((w.points[units.rep(k)] - centre).norm() < (w.points[units.rep(u)] - centre).norm()) u = k;
  const Vec3& target = w.points[units.rep(u)];
  ASSERT_LT((target - centre).norm(), 0.2);
  const Vec3 ray = Vec3::UnitY();
  const UnitAttempt usual = sample_for_unit(units, w.points, u, ray, visibility, safety, 4.0, false);
  EXPECT_FALSE(usual.found) << usual.pose.position.transpose();
  EXPECT_EQ(usual.reason, UnseenReason::kOccluded);  // safe poses behind the wall, which hides it
  const UnitAttempt closer = sample_for_unit(units, w.points, u, ray, visibility, safety, 4.0, true);
  ASSERT_TRUE(closer.found);
  EXPECT_TRUE(closer.closer);
  const Vec3& p = closer.pose.position;
  EXPECT_TRUE(safety.safe(p));
  // Nearer than 0.45 D, or more than 30 degrees off the normal: a pose the usual ones leave out.
  const double range = (p - target).norm(), off_normal = rad2deg(std::acos((p - target).normalized().dot(ray)));
  EXPECT_TRUE(range < 0.45 * 4.0 - 1e-9 || off_normal > 30.0 + 1e-6) << range << " m, " << off_normal << " deg";
  EXPECT_LE(off_normal, 60.0 + 1e-6);
  EXPECT_GT(p.y(), -1.25 + 1.0) << p.transpose();  // in the channel, clear of both walls
  EXPECT_LT(p.y(), 1.25 - 1.0) << p.transpose();
  EXPECT_TRUE(faces_eye(outward_normal(units, u, ray), target, p));
  // The coverage metric's account of the point without a pose that sees it: an admissible pose
  // does (the cover, not the geometry, missed it).
  const std::vector<UnseenCause> causes =
      unseen_causes(w.points, {units.rep(u)}, w.points, map, config);
  EXPECT_EQ(causes.at(0), UnseenCause::kNotChosen);
}

TEST(CloserLooks, TheDeepMiddleOfANarrowChannelIsSeenOnlyWithThem) {
  const Channel w;
  const DecompositionResult d = w.decomposition();
  const Outcome without = plan_channel(w, d, false);
  const Outcome with = plan_channel(w, d, true);
  ASSERT_GT(without.middle, 400u);
  // Without: the deep middle is unseen, and an admissible pose sees each of its points.
  EXPECT_EQ(without.middle_seen, 0u);
  std::vector<std::uint32_t> unseen;
  for (std::size_t i = 0; i < w.points.size(); ++i)
    if (Channel::deep_middle(w.points[i]) && !without.seen[i]) unseen.push_back(static_cast<std::uint32_t>(i));
  const std::vector<UnseenCause> causes =
      unseen_causes(w.points, unseen, w.points, without.result.map, channel_config(false));
  EXPECT_EQ(std::count(causes.begin(), causes.end(), UnseenCause::kNotChosen), static_cast<long>(unseen.size()));
  // With: it is seen, from viewpoints within the channel, clear of both walls.
  EXPECT_GE(with.middle_seen, with.middle * 99 / 100) << with.middle_seen << " of " << with.middle;
  int inside = 0;
  for (const Viewpoint& v : with.result.viewpoints) {
    const Vec3& p = v.pose.position;
    if (std::abs(p.y()) >= 1.25 || std::abs(p.x()) >= 8.0 || p.z() >= 6.0) continue;
    ++inside;
    EXPECT_GE(1.25 - std::abs(p.y()), 1.0) << p.transpose();
    EXPECT_GE(p.z(), 1.5) << p.transpose();
  }
  EXPECT_GT(inside, 0);
}

// The facing test on what a closer look is credited with. The cylinder of the airspace test
// (radius 1.5 m, capped at 16 m, sampled at 0.25 m: coarser than the metric's 0.2 m voxels, so the
// wall's voxels have gaps): from a pose below the cap's plane, 4.5 m under it and 5 m out, lines
// of sight pass through the wall and "see" the top of the cap. A candidate added with the facing
// test is credited only with the units whose outer side it is on: none of the cap's top.
TEST(CloserLooks, ACloserLookIsCreditedOnlyWithTheUnitsThatFaceIt) {
  const std::vector<Vec3> points = scenes::cylinder().points;
  const VoxelGrid lattice(Aabb{Vec3(-2, -2, -0.5), Vec3(2, 2, 16.5)}, 0.4, 0.0);
  const SurfaceUnits units(points, lattice);
  const SparseOccupancy occlusion = SparseOccupancy::of_points(points, 0.2);
  CameraConfig cc;
  cc.max_range_m = 11;
  const Camera camera(cc);
  const VisibilityModel visibility(points, units, occlusion, camera);
  // Outward: from the axis, and up for the cap (as the skeleton's rays leave them).
  std::vector<Vec3> outward(units.size());
  for (std::uint32_t u = 0; u < units.size(); ++u) {
    const Vec3& p = points[units.rep(u)];
    outward[u] = outward_normal(units, u, (p - Vec3(0, 0, std::clamp(p.z(), 1.0, 15.0))).normalized());
  }
  const auto on_top = [&](std::uint32_t u) {
    const Vec3& p = points[units.rep(u)];
    return p.z() > 16.0 - 1e-6 && std::hypot(p.x(), p.y()) < 1.0;
  };
  Pose pose{Vec3(2.2, 4.8, 11.5), 0.0, 0.0};
  look_at(pose.position, Vec3(0, 0.2, 16), pose.pitch_rad, pose.yaw_rad);
  const UnitSet seen = visibility.visible_units(pose);
  ASSERT_GT(std::count_if(seen.begin(), seen.end(), on_top), 0);  // through the wall's gaps
  LazyCover cover(visibility);
  cover.add({pose}, {0}, [&](std::size_t, std::uint32_t u) { return faces_eye(outward[u], points[units.rep(u)], pose.position); });
  cover.run(1);
  ASSERT_EQ(cover.picks().size(), 1u);
  UnitSet facing;
  for (std::uint32_t u : seen)
    if (faces_eye(outward[u], points[units.rep(u)], pose.position)) facing.push_back(u);
  EXPECT_EQ(cover.candidate(cover.picks()[0]).seen, facing);
  EXPECT_EQ(std::count_if(facing.begin(), facing.end(), on_top), 0);
  EXPECT_GT(facing.size(), 20u);  // the wall it faces
}

}  // namespace
}  // namespace fcplan
