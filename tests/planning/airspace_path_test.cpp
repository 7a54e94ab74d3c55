// The airspace as obstacles of the path search (issue 21): a keep-out wall between two positions
// forces the leg around it, and every point of the leg keeps the drone radius from the limits.
#include <gtest/gtest.h>

#include "fcplan/planning/safe_space.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

// The smallest margin along the polyline a, via, b, sampled every centimetre.
double polyline_margin(const Airspace& airspace, const Vec3& a, const std::vector<Vec3>& via, const Vec3& b,
                       double home_z) {
  std::vector<Vec3> pts{a};
  pts.insert(pts.end(), via.begin(), via.end());
  pts.push_back(b);
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const int n = std::max(1, static_cast<int>((pts[i + 1] - pts[i]).norm() / 0.01));
    for (int k = 0; k <= n; ++k) m = std::min(m, airspace_margin_m(airspace, pts[i] + (pts[i + 1] - pts[i]) * k / n, home_z));
  }
  return m;
}

TEST(AirspacePath, AKeepOutWallForcesTheLegAroundIt) {
  const auto scene = scenes::cylinder();
  ViewpointStageConfig config(test::paper_config());
  config.scene.start_m = scene.start_m;
  // A wall 0.4 m thick, 6 m wide, 6 m tall, between two positions 3 m apart beside the cylinder.
  config.airspace.keep_out_boxes_m = {{5.2, -3.0, 5.0, 5.6, 3.0, 11.0}};
  VoxelMap map = build_volumetric_map(scene.points, config);
  mark_airspace_limits(map, config);
  const Vec3 a(4.0, 0, 8), b(7.0, 0, 8);
  {
    VoxelMap plain = build_volumetric_map(scene.points, ViewpointStageConfig(test::paper_config()));
    EXPECT_TRUE(SafeSpace(plain).segment_free(a, b)) << "without the wall the way is straight";
  }
  const SafeSpace space(map);
  EXPECT_FALSE(space.segment_free(a, b));
  const Leg leg = space.leg(a, b);
  ASSERT_TRUE(leg.reachable);
  EXPECT_TRUE(leg.searched);
  // Any way round crosses the wall's plane x = 5.4 outside the wall grown by the drone radius.
  const double r = config.scene.drone_radius_m;
  EXPECT_GT(leg.length_m, std::hypot(1.4, 3.0 + r) + std::hypot(1.6, 3.0 + r));
  // and the lattice rounds the wall out by up to a voxel diagonal.
  const double rounded = 3.0 + r + map.inflated.resolution() * std::sqrt(3.0);
  EXPECT_LT(leg.length_m, 1.3 * (std::hypot(1.4, rounded) + std::hypot(1.6, rounded)));
  EXPECT_GE(polyline_margin(config.airspace, a, leg.via, b, scene.start_m.z()), r);
}

// The fence and ceiling close the map: the flight cannot leave the fence by passing outside the
// grid, and free space the start cannot reach is internal.
TEST(AirspacePath, TheFenceAndCeilingBoundTheSearch) {
  const auto scene = scenes::cylinder();
  ViewpointStageConfig config(test::paper_config());
  config.scene.start_m = scene.start_m;  // (11.5, 0, 0)
  config.airspace.fence_m = {{-6, -6}, {14, -6}, {14, 6}, {-6, 6}, {-6, -6}};
  config.airspace.ceiling_m = 12.0;
  VoxelMap map = build_volumetric_map(scene.points, config);
  mark_airspace_limits(map, config);
  const SafeSpace space(map);
  // From one side of the cylinder to the other, across its top (16 m) would be shortest without
  // the ceiling; the leg goes round, and stays in the fence.
  const Vec3 a(0, -4.5, 10), b(0, 4.5, 10);
  const Leg leg = space.leg(a, b);
  ASSERT_TRUE(leg.reachable);
  EXPECT_GE(polyline_margin(config.airspace, a, leg.via, b, scene.start_m.z()), config.scene.drone_radius_m);
  for (const Vec3& v : leg.via) EXPECT_LT(v.z(), 12.0);
  // Just outside the fence and above the ceiling the map is blocked.
  EXPECT_TRUE(space.blocked(Vec3(0, 6.4, 5)));
  EXPECT_TRUE(space.blocked(Vec3(0, 0, 12.3)));
  EXPECT_FALSE(space.blocked(Vec3(0, 4.5, 5)));
}

}  // namespace
}  // namespace fcplan
