// The airspace on a voxel grid, against the exact margins (core/airspace.hpp) as the oracle: every
// point within the inflation of a limit lies in a marked voxel, and no marked voxel lies far from one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcplan/geometry/airspace_voxels.hpp"

namespace fcplan {
namespace {

Airspace site() {
  Airspace a;
  a.keep_out_boxes_m = {{2.0, -3.0, 1.0, 4.5, 3.0, 6.0}};
  a.keep_out_prisms = {{{{-6, -6}, {-1, -5}, {-3, -1}, {-6, -6}}, 2.0, 5.0}};  // a triangle
  a.fence_m = {{-9, -8}, {9, -9}, {8, 9}, {-8, 8}, {-9, -8}};
  a.ceiling_m = 9.0;
  return a;
}

TEST(AirspaceVoxels, EveryPointNearALimitIsBlockedAndNoBlockedVoxelIsFarFromOne) {
  const Airspace a = site();
  const double home_z = 0.5, inflation = 0.45, res = 0.4;
  VoxelGrid grid(Aabb{Vec3(-12, -12, -1), Vec3(12, 12, 12)}, res, 0.0);
  const std::size_t marked = mark_airspace(grid, a, home_z, inflation);
  EXPECT_GT(marked, 0u);
  std::size_t ones = 0;
  for (auto v : grid.data()) ones += v;
  EXPECT_EQ(ones, marked);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-11.9, 11.9), uz(-0.9, 11.9);
  int near = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 p(ux(rng), ux(rng), uz(rng));
    if (airspace_margin_m(a, p, home_z) < inflation) {
      ++near;
      ASSERT_EQ(grid.at(p), 1) << p.transpose() << " margin " << airspace_margin_m(a, p, home_z);
    }
  }
  EXPECT_GT(near, 1000);
  // Tight: a marked voxel off the grid's outer layer has its centre within a voxel diagonal of the
  // inflated limits.
  const Index3 d = grid.dims();
  for (std::size_t k = 0; k < grid.size(); ++k) {
    if (!grid.data()[k]) continue;
    const Index3 v = grid.unlinear(k);
    if (v.x() == 0 || v.y() == 0 || v.z() == 0 || v.x() == d.x() - 1 || v.y() == d.y() - 1 || v.z() == d.z() - 1)
      continue;
    const Vec3 c = grid.centre_of(v);
    ASSERT_LT(airspace_margin_m(a, c, home_z), inflation + res * std::sqrt(3.0)) << c.transpose();
  }
}

TEST(AirspaceVoxels, ClosedFacesKeepTheFlightInTheMap) {
  VoxelGrid grid(Aabb{Vec3(0, 0, 0), Vec3(4, 4, 4)}, 0.5, 0.0);
  const Index3 d = grid.dims();
  EXPECT_EQ(close_faces(grid, {{{true, false}, {false, false}, {false, true}}}),
            static_cast<std::size_t>(d.y() * d.z() + d.x() * d.y() - d.y()));  // x = 0 and the top, sharing a row
  EXPECT_EQ(grid.get(Index3(0, 3, 3)), 1);
  EXPECT_EQ(grid.get(Index3(d.x() - 1, 3, 3)), 0);
  EXPECT_EQ(grid.get(Index3(3, 3, d.z() - 1)), 1);
  EXPECT_EQ(grid.get(Index3(3, 3, 0)), 0);
  Airspace far;
  far.ceiling_m = 100.0;  // above the grid: nothing to mark
  EXPECT_EQ(mark_airspace(grid, far, 0.0, 0.3), 0u);
  EXPECT_EQ(mark_airspace(grid, Airspace{}, 0.0, 0.3), 0u);
}

TEST(AirspaceVoxels, ALimitReachesABoxWhenItForbidsAPointOfIt) {
  const Aabb box{Vec3(0, 0, 0), Vec3(10, 10, 10)};
  Airspace a;
  a.keep_out_boxes_m = {{11, 0, 0, 12, 1, 1}};
  EXPECT_FALSE(airspace_reaches(a, box, 0.0));
  a.keep_out_boxes_m = {{9, 9, 9, 12, 12, 12}};
  EXPECT_TRUE(airspace_reaches(a, box, 0.0));
  a.keep_out_boxes_m.clear();
  a.fence_m = {{-1, -1}, {11, -1}, {11, 11}, {-1, 11}, {-1, -1}};
  EXPECT_FALSE(airspace_reaches(a, box, 0.0));
  a.fence_m = {{-1, -1}, {9, -1}, {9, 11}, {-1, 11}, {-1, -1}};
  EXPECT_TRUE(airspace_reaches(a, box, 0.0));
  a.fence_m = {{20, 20}, {30, 20}, {30, 30}, {20, 20}};  // the box lies outside it
  EXPECT_TRUE(airspace_reaches(a, box, 0.0));
  a.fence_m.clear();
  a.ceiling_m = 11.0;
  EXPECT_FALSE(airspace_reaches(a, box, 0.0));
  EXPECT_TRUE(airspace_reaches(a, box, -2.0));
}

TEST(AirspaceVoxels, MapBoundsReachPastTheStructureButNotPastTheLimits) {
  const Aabb structure{Vec3(-2, -2, 0), Vec3(2, 2, 10)};
  Airspace a;
  EXPECT_TRUE(airspace_map_bounds(structure, 8.0, a, 0.0, 0.5, 0.4).max.isApprox(Vec3(10, 10, 18)));
  a.fence_m = {{-5, -20}, {5, -20}, {5, 20}, {-5, 20}, {-5, -20}};
  a.ceiling_m = 6.0;  // below the structure's top: the box never shrinks below the structure
  const Aabb b = airspace_map_bounds(structure, 8.0, a, 1.0, 0.5, 0.4);
  EXPECT_NEAR(b.max.x(), 5.9, 1e-12);
  EXPECT_NEAR(b.min.x(), -5.9, 1e-12);
  EXPECT_NEAR(b.max.y(), 10.0, 1e-12);
  EXPECT_NEAR(b.max.z(), 10.0, 1e-12);
  EXPECT_NEAR(b.min.z(), -8.0, 1e-12);
}

}  // namespace
}  // namespace fcplan
