// Safe flight corridors on hand-built voxel maps, and the Trajectory type's sampling.
#include <gtest/gtest.h>

#include <cmath>

#include "fcplan/core/error.hpp"
#include "fcplan/trajectory/corridor.hpp"
#include "fcplan/trajectory/trajectory.hpp"

namespace fcplan {
namespace {

VoxelGrid empty_grid() { return VoxelGrid(Aabb{Vec3(-10, -10, -10), Vec3(10, 10, 10)}, 0.5, 0.0); }

bool contains(const Aabb& box, const Vec3& p) { return in_box(box, p, 1e-9); }

TEST(Corridor, FreeSpaceGivesOneBoxGrownByTheLimit) {
  const VoxelGrid grid = empty_grid();
  CorridorOptions options;
  options.max_growth_m = 2.0;
  const auto parts = build_corridors(Vec3(0.1, 0.1, 0.1), Vec3(4.1, 2.1, 0.1), grid, options);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_FALSE(parts[0].blocked);
  EXPECT_TRUE(contains(parts[0].box, parts[0].a));
  EXPECT_TRUE(contains(parts[0].box, parts[0].b));
  // The stretch's voxels span [0, 4.5] x [0, 2.5] x [0, 0.5]; four layers of 0.5 m grow each face.
  EXPECT_NEAR(parts[0].box.min.x(), -2.0, 1e-9);
  EXPECT_NEAR(parts[0].box.max.x(), 6.5, 1e-9);
  EXPECT_NEAR(parts[0].box.max.z(), 2.5, 1e-9);
}

TEST(Corridor, BoxesStopAtTheFloorUnlessTheStretchIsLower) {
  const VoxelGrid grid = empty_grid();
  CorridorOptions options;
  options.max_growth_m = 2.0;
  options.floor_z = 0.3;
  const auto high = build_corridors(Vec3(0.1, 0.1, 1.1), Vec3(4.1, 0.1, 1.1), grid, options);
  ASSERT_EQ(high.size(), 1u);
  EXPECT_NEAR(high[0].box.min.z(), 0.3, 1e-9) << "grown down to the floor, not the 2 m limit";
  EXPECT_NEAR(high[0].box.max.z(), 3.5, 1e-9) << "the other faces grow as before";
  const auto low = build_corridors(Vec3(0.1, 0.1, -0.9), Vec3(4.1, 0.1, 1.1), grid, options);
  ASSERT_EQ(low.size(), 1u);
  EXPECT_NEAR(low[0].box.min.z(), -0.9, 1e-9) << "a stretch below the floor keeps its own extent";
  EXPECT_TRUE(contains(low[0].box, low[0].a));
}

TEST(Corridor, GrowthStopsAtOccupiedVoxels) {
  VoxelGrid grid = empty_grid();
  grid.set(grid.index_of(Vec3(0.2, 1.7, 0.2)), 1);  // one occupied voxel 1.5 m to the side
  const auto parts = build_corridors(Vec3(-2.2, 0.2, 0.2), Vec3(2.2, 0.2, 0.2), grid, CorridorOptions{});
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_LE(parts[0].box.max.y(), 1.5 + 1e-9) << "the +y face stops below the occupied voxel";
  EXPECT_TRUE(voxels_free(grid, grid.index_of(parts[0].box.min + Vec3::Constant(1e-6)),
                          grid.index_of(parts[0].box.max - Vec3::Constant(1e-6))));
}

TEST(Corridor, DiagonalPastACornerIsSplitIntoFreeBoxes) {
  VoxelGrid grid = empty_grid();
  // A block [3, 4] x [-4, -3] in the corner of the stretch's bounding box, 0.85 m off the diagonal.
  for (double x = 3.25; x < 4.0; x += 0.5)
    for (double y = -3.75; y < -3.0; y += 0.5)
      for (double z = -1.75; z < 2.0; z += 0.5) grid.set(grid.index_of(Vec3(x, y, z)), 1);
  const Vec3 a(0.1, -4.1, 0.1), b(4.1, -0.1, 0.1);
  const auto parts = build_corridors(a, b, grid, CorridorOptions{});
  ASSERT_GT(parts.size(), 1u);
  EXPECT_LT((parts.front().a - a).norm(), 1e-12);
  EXPECT_LT((parts.back().b - b).norm(), 1e-12);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    EXPECT_FALSE(parts[k].blocked);
    if (k > 0) {
      EXPECT_LT((parts[k].a - parts[k - 1].b).norm(), 1e-12) << "parts chain end to start";
    }
    EXPECT_TRUE(contains(parts[k].box, parts[k].a));
    EXPECT_TRUE(contains(parts[k].box, parts[k].b));
    EXPECT_TRUE(voxels_free(grid, grid.index_of(parts[k].box.min + Vec3::Constant(1e-6)),
                            grid.index_of(parts[k].box.max - Vec3::Constant(1e-6))));
  }
}

TEST(Corridor, AStretchThroughAWallIsBlockedOnceNotSplitForever) {
  VoxelGrid grid = empty_grid();
  for (double y = -5; y < 5; y += 0.5)
    for (double z = -5; z < 5; z += 0.5) grid.set(grid.index_of(Vec3(1.25, y, z)), 1);
  const auto parts = build_corridors(Vec3(-3.1, 0.1, 0.1), Vec3(4.1, 0.1, 0.1), grid, CorridorOptions{});
  int blocked = 0;
  for (const auto& p : parts) blocked += p.blocked;
  EXPECT_EQ(blocked, 1);
  EXPECT_LT(parts.size(), 12u);
}

TEST(Corridor, BoxExcursion) {
  const Aabb box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_EQ(box_excursion(box, Vec3(0.5, 0.5, 0.5)), 0.0);
  EXPECT_NEAR(box_excursion(box, Vec3(2, 0.5, -1)), std::sqrt(2.0), 1e-12);
}

TEST(TrajectoryType, SamplesPiecesAtTheirOwnTimes) {
  // x(t) = t on the first piece (2 s), then x(t) = 2 + 3 t (1 s): sampling must pick the right piece.
  TrajectoryPiece a, b;
  a.duration_s = 2.0;
  a.coefficients(1, 0) = 1.0;
  b.duration_s = 1.0;
  b.coefficients(0, 0) = 2.0;
  b.coefficients(1, 0) = 3.0;
  b.coefficients(0, kYawDim) = 4.0;  // yaw stays unwrapped
  const Trajectory traj({a, b});
  EXPECT_DOUBLE_EQ(traj.duration_s(), 3.0);
  EXPECT_EQ(traj.piece_at(1.999), 0u);
  EXPECT_EQ(traj.piece_at(2.0), 1u);
  EXPECT_EQ(traj.piece_at(5.0), 1u);
  EXPECT_NEAR(traj.sample(1.5).position.x(), 1.5, 1e-12);
  EXPECT_NEAR(traj.sample(2.5).position.x(), 3.5, 1e-12);
  EXPECT_NEAR(traj.sample(2.5).velocity.x(), 3.0, 1e-12);
  EXPECT_NEAR(traj.sample(2.5).yaw_rad, 4.0, 1e-12);
  EXPECT_NEAR(traj.sample(99.0).position.x(), 5.0, 1e-12) << "clamped to the end";
  const auto samples = traj.sample_every(0.7);
  ASSERT_EQ(samples.size(), 6u);  // 0, 0.7, 1.4, 2.1, 2.8 and the end 3.0
  EXPECT_NEAR(samples[3].position.x(), 2.0 + 3.0 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(samples.back().t_s, 3.0);
  TrajectoryPiece negative;
  negative.duration_s = -1.0;
  EXPECT_THROW(Trajectory({negative}), Error);
}

}  // namespace
}  // namespace fcplan
