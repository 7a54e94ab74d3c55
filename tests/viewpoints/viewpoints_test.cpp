// Viewpoint generation (paper V) on worlds with known answers: a cylinder is covered from a ring of
// viewpoints aimed at its axis at distance D; a box building gets no viewpoint inside it, under the
// ground's safe height or near its surface; a closed shell's inside is never a viewpoint's place.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcplan/core/angles.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/skeleton/decomposition.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"
#include "free_space_oracle.hpp"
#include "viewpoint_test_support.hpp"

namespace fcplan {
namespace {

std::vector<Pose> poses_of(const ViewpointResult& r) {
  std::vector<Pose> out;
  for (const Viewpoint& v : r.viewpoints) out.push_back(v.pose);
  return out;
}

// The side of an open vertical cylinder (radius 1.5 m, 16 m tall): every viewpoint stands outside at
// about D from the surface, level with the side, looking at the axis; together they see it all.
TEST(Viewpoints, CylinderIsCoveredFromARingAimedAtItsAxis) {
  const double radius = 1.5, height = 16.0;
  SurfaceCloud cloud;
  cloud.points = scenes::sample_tubes({{Vec3(0, 0, 0), Vec3(0, 0, height), radius, false, false}}, 0.25);
  PlannerConfig config = test::paper_config();
  config.viewpoints.distance_m = 5.0;
  config.camera.max_range_m = 9.0;
  const DecompositionResult d = test::axis_decomposition(cloud.points, Vec3(0, 0, 0), Vec3(0, 0, height), 1.0);
  const ViewpointResult r = generate_viewpoints(cloud, d, config);
  ASSERT_GE(r.viewpoints.size(), 3u);
  for (const Viewpoint& v : r.viewpoints) {
    const Vec3& p = v.pose.position;
    const double radial = std::hypot(p.x(), p.y());
    EXPECT_NEAR(radial - radius, *config.viewpoints.distance_m, 1.0) << p.transpose();
    // Aimed at the axis: the horizontal view direction points back along the radius.
    const Vec3 look(std::cos(v.pose.yaw_rad), std::sin(v.pose.yaw_rad), 0.0);
    const Vec3 inward = -Vec3(p.x(), p.y(), 0.0).normalized();
    EXPECT_GT(look.dot(inward), std::cos(deg2rad(20.0))) << p.transpose();
    EXPECT_LT(std::abs(rad2deg(v.pose.pitch_rad)), 60.0) << p.transpose();
  }
  EXPECT_GT(test::viewpoint_coverage(cloud.points, poses_of(r), config), 99.0);
}

// The synthetic box building on its ground, decomposed by the real skeleton stage.
TEST(Viewpoints, BoxBuildingViewpointsAreOutsideAboveTheGroundAndClear) {
  const scenes::SyntheticScene scene = scenes::box_building();
  SurfaceCloud cloud;
  cloud.points = scene.points;
  PlannerConfig config = test::paper_config();
  config.scene.has_ground = true;
  config.scene.ground_z_m = scene.ground_z_m;
  config.scene.start_m = scene.start_m;
  config.viewpoints.distance_m = 6.0;
  const DecompositionResult d = decompose(cloud, config.skeleton);
  const ViewpointResult r = generate_viewpoints(cloud, d, config);
  ASSERT_FALSE(r.viewpoints.empty());
  const scenes::Box& box = scene.boxes.front();
  const KdTree tree(cloud.points);
  for (const Viewpoint& v : r.viewpoints) {
    const Vec3& p = v.pose.position;
    const bool inside = (p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all();
    EXPECT_FALSE(inside) << p.transpose();
    EXPECT_GE(p.z(), *config.scene.ground_z_m + config.scene.ground_safe_height_m) << p.transpose();
    EXPECT_GE(std::sqrt(tree.nearest(p).distance_sq), *config.viewpoints.min_clearance_m - 1e-9) << p.transpose();
    EXPECT_TRUE(r.map.is_free(p)) << p.transpose();
  }
  EXPECT_GT(test::viewpoint_coverage(cloud.points, poses_of(r), config), 90.0);
}

// The internal space (V-A): the voxels before the first occupied one on the ray from each oriented
// skeleton point to the first point of each surface unit allocated to it, against
// traverse_segment's own walk of the same rays. Random clouds of boxes and scatter, several points
// a unit; owners at random, some points without one.
TEST(Viewpoints, InternalSpaceIsTheVoxelsBeforeTheSurfaceOnEachSamplingRay) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  for (int world = 0; world < 4; ++world) {
    std::vector<Vec3> points;
    for (int b = 0; b < 3; ++b) {
      const Vec3 lo(8.0 * d(rng), 8.0 * d(rng), 4.0 * d(rng));
      scenes::add_box_surface({lo, lo + Vec3(1.0 + 3.0 * d(rng), 1.0 + 3.0 * d(rng), 1.0 + 2.0 * d(rng)), true}, 0.25,
                              points);
    }
    for (int k = 0; k < 300; ++k) points.emplace_back(12.0 * d(rng), 12.0 * d(rng), 7.0 * d(rng));
    PlannerConfig config;
    config.scene.map_resolution_m = 0.4;
    VoxelMap map = build_volumetric_map(points, config);
    RayOwners owners;
    owners.owner.assign(points.size(), -1);
    for (int o = 0; o < 20; ++o) {
      owners.origin.emplace_back(12.0 * d(rng), 12.0 * d(rng), 7.0 * d(rng));
      owners.subspace.push_back(0);
    }
    for (std::size_t i = 0; i < points.size(); ++i)
      if (rng() % 5 != 0) owners.owner[i] = static_cast<int>(rng() % owners.origin.size());
    const SurfaceUnits units(points, map.occupied);
    VoxelGrid expected = map.internal;
    for (std::size_t u = 0; u < units.size(); ++u)
      for (auto p = units.points_begin(u); p != units.points_end(u); ++p) {
        const int o = owners.owner[*p];
        bool first = o >= 0;  // the unit's first point with this owner
        for (auto q = units.points_begin(u); q != p && first; ++q) first = owners.owner[*q] != o;
        if (!first) continue;
        traverse_segment(map.occupied, owners.origin[o], points[*p], [&](const Index3& v) {
          if (!map.occupied.inside(v)) return true;
          if (map.occupied.get(v) != 0) return false;
          expected.set(v, 1);
          return true;
        });
      }
    mark_internal_space(points, units, owners, map);
    std::size_t marked = 0;
    for (auto v : expected.data()) marked += v;
    ASSERT_GT(marked, 1000u) << "world " << world;
    EXPECT_EQ(map.internal.data(), expected.data()) << "world " << world;
  }
}

// A closed hollow box: its inside is enclosed free space once the map is inflated. The flood from
// the grid's faces marks exactly the inside as internal and leaves the outside free.
TEST(Viewpoints, FreeSpaceEnclosedByTheStructureIsMarkedInternal) {
  std::vector<Vec3> points;
  scenes::add_box_surface({Vec3(0, 0, 0), Vec3(6, 6, 6), true}, 0.2, points);
  PlannerConfig config = test::paper_config();
  VoxelMap map = build_volumetric_map(points, config);
  const Vec3 centre(3, 3, 3), outside(-1.5, 3, 3);
  ASSERT_TRUE(map.is_free(centre));  // no ray marked it: only the flood can tell it is enclosed
  ASSERT_TRUE(map.is_free(outside));
  const std::size_t marked = mark_enclosed_space(map);
  EXPECT_FALSE(map.is_free(centre));
  EXPECT_TRUE(map.is_free(outside));
  // About the inside's volume: (6 m - 2 x (voxel + inflation))^3 at 0.4 m voxels, give or take a layer.
  const double side = 6.0 / *config.scene.map_resolution_m;
  EXPECT_GT(static_cast<double>(marked), std::pow(side - 4.0, 3));
  EXPECT_LT(static_cast<double>(marked), std::pow(side, 3));
  EXPECT_EQ(mark_enclosed_space(map), 0u);  // a second flood finds nothing more
}

// A bell: the box above without its bottom face, standing on the ground. Its inside opens only
// below the ground: enclosed with the flight floor, open without it.
TEST(Viewpoints, APocketOpenOnlyBelowTheFlightFloorIsEnclosed) {
  std::vector<Vec3> bell;
  scenes::add_box_surface({Vec3(0, 0, 0), Vec3(6, 6, 6), false}, 0.2, bell);  // no bottom face
  PlannerConfig config = test::paper_config();
  config.scene.has_ground = true;
  config.scene.ground_z_m = 0.0;
  config.scene.start_m = Vec3(-5, 3, 1.5);
  const Vec3 centre(3, 3, 3), outside(-1.5, 3, 3);
  VoxelMap open = build_volumetric_map(bell, config);
  EXPECT_EQ(mark_enclosed_space(open), 0u);
  EXPECT_TRUE(open.is_free(centre));
  VoxelMap held = build_volumetric_map(bell, config);
  EXPECT_GT(mark_enclosed_space(held, config.scene.flight_floor_m()), 0u);
  EXPECT_FALSE(held.is_free(centre));
  EXPECT_TRUE(held.is_free(outside));
}

// Random voxel worlds dense enough to hold many pockets, some touching the grid's faces: the
// run-based components mark exactly what a voxel-by-voxel flood from the faces does not reach.
TEST(Viewpoints, EnclosedSpaceAgreesWithAVoxelFloodOnRandomWorlds) {
  std::mt19937_64 rng(7);
  for (int world = 0; world < 20; ++world) {
    const Aabb box{Vec3::Zero(), Vec3(5.0 + world % 4, 6.0, 4.0 + world % 3)};
    VoxelMap map;
    map.inflated = VoxelGrid(box, 0.4, 0.0);
    map.internal = VoxelGrid(box, 0.4, 0.0);
    const double blocked_share = 0.45 + 0.02 * (world % 10);
    for (auto& v : map.inflated.data()) v = (rng() % 1000) < blocked_share * 1000 ? 1 : 0;
    for (auto& v : map.internal.data()) v = (rng() % 1000) < 30 ? 1 : 0;
    // The oracle: the free components by breadth-first floods; those off the grid's faces are enclosed.
    const auto oracle = test::free_components(map.inflated, [&](const Index3& c) {
      const std::size_t k = map.inflated.linear(c);
      return map.inflated.data()[k] == 0 && map.internal.data()[k] == 0;
    });
    auto expected = map.internal.data();
    std::size_t expected_marked = 0;
    for (std::size_t k = 0; k < expected.size(); ++k)
      if (oracle.label[k] >= 0 && !oracle.outside[oracle.label[k]]) expected[k] = 1, ++expected_marked;
    ASSERT_GT(expected_marked, 0u) << "world " << world << " has no pocket: the test would prove nothing";
    EXPECT_EQ(mark_enclosed_space(map), expected_marked) << "world " << world;
    EXPECT_EQ(map.internal.data(), expected) << "world " << world;
  }
}

}  // namespace
}  // namespace fcplan
