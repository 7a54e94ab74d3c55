// The occlusion half of the visibility model: the world-aligned occupancy and line_of_sight against
// brute-force sampling of the segment, and the bit bricks' walk (the metric's) against both.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcplan/geometry/sight_walk.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/visibility.hpp"

namespace fcplan {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::vector<Vec3> random_cloud(std::mt19937_64& rng, int n, double lo, double hi) {
  std::vector<Vec3> pts(static_cast<std::size_t>(n));
  for (auto& p : pts) p = Vec3(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
  return pts;
}

TEST(Occupancy, GridIsAlignedToTheWorldOrigin) {
  // Whatever the cloud's minimum corner, voxel boundaries lie at multiples of the resolution.
  for (double shift : {0.0, 0.05, 0.13, -7.31}) {
    const std::vector<Vec3> cloud = {Vec3(shift, shift, shift), Vec3(3, 3, 3)};
    const VoxelGrid g = occupancy_grid(cloud, 0.2);
    for (int k = 0; k < 3; ++k) {
      const double q = g.origin()[k] / 0.2;
      EXPECT_NEAR(q, std::round(q), 1e-9) << "shift " << shift;
    }
    EXPECT_EQ(g.index_of(Vec3(1.01, 1.01, 1.01)), g.index_of(Vec3(1.19, 1.19, 1.19)));
    EXPECT_NE(g.index_of(Vec3(1.19, 1.0, 1.0)), g.index_of(Vec3(1.21, 1.0, 1.0)));
    // Two voxels of padding: the 3x3x3 block of every point is inside.
    EXPECT_TRUE(g.inside(g.index_of(cloud[0]) - Index3::Ones()));
    EXPECT_TRUE(g.inside(g.index_of(cloud[1]) + Index3::Ones()));
  }
}

// Oracle: the segment sampled densely; blocked when a sample lands in an occupied voxel outside
// the target's 3x3x3 block.
bool sampled_line_of_sight(const VoxelGrid& occ, const Vec3& eye, const Vec3& point) {
  const Index3 target = occ.index_of(point);
  const int n = 20000;
  for (int s = 0; s <= n; ++s) {
    const Index3 v = occ.index_of(eye + (point - eye) * (double(s) / n));
    if ((v - target).cwiseAbs().maxCoeff() > 1 && occ.get(v)) return false;
  }
  return true;
}

TEST(Occupancy, LineOfSightMatchesDenseSampling) {
  std::mt19937_64 rng(17);
  const std::vector<Vec3> cloud = random_cloud(rng, 400, -3, 3);  // a sparse random occluder field
  const VoxelGrid bytes = occupancy_grid(cloud, 0.2);
  const SparseOccupancy bits = SparseOccupancy::of_points(cloud, 0.2);
  int mismatches = 0, blocked = 0;
  const int trials = 600;
  for (int t = 0; t < trials; ++t) {
    const Vec3 eye(uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, -5, 5));
    const Vec3 point = cloud[static_cast<std::size_t>(rng() % cloud.size())];
    const bool got = line_of_sight(bytes, eye, point);
    ASSERT_EQ(line_of_sight_from_target(bits, eye, point), got);  // the two walks agree exactly
    mismatches += got != sampled_line_of_sight(bytes, eye, point) ? 1 : 0;
    blocked += got ? 0 : 1;
  }
  // A sample may skip a voxel that the segment clips within 1e-4 of an edge; allow a very few.
  EXPECT_LE(mismatches, 2);
  EXPECT_GT(blocked, trials / 10);  // the field blocks some rays and not others
  EXPECT_LT(blocked, trials * 9 / 10);
}

TEST(Occupancy, AnEyeInsideTheTargetsBlockAlwaysSees) {
  const std::vector<Vec3> cloud = {Vec3(1.1, 1.1, 1.1), Vec3(1.3, 1.1, 1.1), Vec3(1.5, 1.1, 1.1)};
  const VoxelGrid bytes = occupancy_grid(cloud, 0.2);
  const SparseOccupancy bits = SparseOccupancy::of_points(cloud, 0.2);
  EXPECT_TRUE(line_of_sight(bytes, Vec3(1.31, 1.12, 1.1), cloud[0]));
  EXPECT_FALSE(line_of_sight(bytes, Vec3(1.9, 1.1, 1.1), Vec3(0.7, 1.1, 1.1)));  // the row occludes
  EXPECT_TRUE(line_of_sight_from_target(bits, Vec3(1.31, 1.12, 1.1), cloud[0]));
  EXPECT_FALSE(line_of_sight_from_target(bits, Vec3(1.9, 1.1, 1.1), Vec3(0.7, 1.1, 1.1)));
}

}  // namespace
}  // namespace fcplan
