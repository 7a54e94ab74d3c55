// The walk from the target (paper V-B) answers exactly what the one-way traversal of the shared
// occlusion model answers, on random rays through random voxel worlds, with and without the eye's
// clear ball; and the compact occupancy is the metric's grid.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "fcplan/geometry/sight_walk.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/visibility.hpp"

namespace fcplan {
namespace {

// Uniform in [lo, hi) from the top 53 bits (no std::uniform_*: identical on every platform).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Vec3 random_point(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  return {uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()), uniform(rng, lo.z(), hi.z())};
}

// A random cloud in a 6 x 5 x 4 m box: scattered points plus a few dense walls.
std::vector<Vec3> random_world(std::mt19937_64& rng, int scattered) {
  std::vector<Vec3> pts;
  for (int i = 0; i < scattered; ++i) pts.push_back(random_point(rng, Vec3(0, 0, 0), Vec3(6, 5, 4)));
  for (int w = 0; w < 3; ++w) {
    const double x = uniform(rng, 0.5, 5.5);
    for (double y = 1; y < 4; y += 0.1)
      for (double z = 0.5; z < 3.5; z += 0.1) pts.emplace_back(x, y, z);
  }
  return pts;
}

TEST(SparseOccupancy, SameLatticeAndVoxelsAsTheMetricGrid) {
  std::mt19937_64 rng(7);
  for (double res : {0.2, 0.37}) {
    const auto pts = random_world(rng, 400);
    const VoxelGrid dense = occupancy_grid(pts, res);
    const SparseOccupancy sparse = SparseOccupancy::of_points(pts, res);
    ASSERT_EQ(sparse.dims(), dense.dims());
    ASSERT_EQ(sparse.origin(), dense.origin());
    for (std::size_t k = 0; k < dense.size(); ++k) ASSERT_EQ(sparse.get(dense.unlinear(k)), dense.data()[k]) << k;
    EXPECT_EQ(sparse.get(Index3(-1, 0, 0)), 0);
    EXPECT_EQ(sparse.get(dense.dims()), 0);
    const SparseOccupancy copied = SparseOccupancy::of_grid(dense);
    for (std::size_t k = 0; k < dense.size(); ++k) ASSERT_EQ(copied.get(dense.unlinear(k)), dense.data()[k]);
  }
}

TEST(SightWalk, ReversedWalkRetracesTheForwardVoxels) {
  std::mt19937_64 rng(11);
  for (int r = 0; r < 2000; ++r) {
    const Vec3 a = random_point(rng, Vec3(-2, -2, -2), Vec3(8, 8, 8));
    const Vec3 b = random_point(rng, Vec3(-2, -2, -2), Vec3(8, 8, 8));
    const SegmentCrossings c(Vec3(0.1, -0.3, 0.2), 0.2, a, b);
    std::vector<Index3> forward, backward;
    ForwardCursor f(c);
    BackwardCursor bw(c);
    for (int i = 0; i <= c.total; ++i) {
      forward.push_back(f.voxel());
      backward.push_back(bw.voxel());
      if (i < c.total) {
        f.advance();
        bw.retreat();
      }
    }
    ASSERT_EQ(forward.back(), c.last);
    ASSERT_EQ(backward.back(), c.first);
    for (int i = 0; i <= c.total; ++i) ASSERT_EQ(forward[i], backward[c.total - i]) << "ray " << r << " step " << i;
  }
}

TEST(SightWalk, BoxJumpLandsWhereTheStepByStepWalkLeavesTheBox) {
  std::mt19937_64 rng(5);
  auto inside = [](const Index3& v, const Index3& lo, const Index3& hi) {
    return (v.array() >= lo.array()).all() && (v.array() <= hi.array()).all();
  };
  for (int r = 0; r < 4000; ++r) {
    const Vec3 a = random_point(rng, Vec3(-5, -5, -5), Vec3(9, 9, 9));
    const Vec3 b = random_point(rng, Vec3(-5, -5, -5), Vec3(9, 9, 9));
    const SegmentCrossings c(Vec3(0.1, -0.3, 0.2), 0.2, a, b);
    const int start = c.total > 0 ? static_cast<int>(rng() % (c.total + 1)) : 0;
    // A random box around the voxel reached after `start` steps (from either end).
    auto box_around = [&](const Index3& v, Index3& lo, Index3& hi) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = v[k] - static_cast<int>(rng() % 9);
        hi[k] = v[k] + static_cast<int>(rng() % 9);
      }
    };
    ForwardCursor jump(c), walk(c);
    for (int i = 0; i < start; ++i) {
      jump.advance();
      walk.advance();
    }
    Index3 lo, hi;
    box_around(jump.voxel(), lo, hi);
    jump.skip_box(lo, hi);
    while (walk.index() < c.total && inside(walk.voxel(), lo, hi)) walk.advance();
    ASSERT_EQ(jump.index(), walk.index()) << r;
    ASSERT_EQ(jump.voxel(), walk.voxel()) << r;
    BackwardCursor bjump(c), bwalk(c);
    for (int i = 0; i < start; ++i) {
      bjump.retreat();
      bwalk.retreat();
    }
    box_around(bjump.voxel(), lo, hi);
    bjump.skip_box(lo, hi);
    while (bwalk.index() > 0 && inside(bwalk.voxel(), lo, hi)) bwalk.retreat();
    ASSERT_EQ(bjump.index(), bwalk.index()) << r;
    ASSERT_EQ(bjump.voxel(), bwalk.voxel()) << r;
  }
}

TEST(SparseOccupancy, BlockViewsReadTheGridAndTheirFreeBoxesAreFree) {
  std::mt19937_64 rng(3);
  std::vector<Vec3> pts;
  for (int i = 0; i < 60; ++i) pts.push_back(random_point(rng, Vec3(0, 0, 0), Vec3(30, 20, 10)));
  const VoxelGrid dense = occupancy_grid(pts, 0.2);
  const SparseOccupancy sparse = SparseOccupancy::of_points(pts, 0.2);
  int boxes = 0;
  for (int r = 0; r < 300; ++r) {
    const Index3 v = sparse.index_of(random_point(rng, Vec3(-8, -8, -8), Vec3(38, 28, 18)));
    SparseOccupancy::BlockView view;
    sparse.view(v, view);
    ASSERT_TRUE(view.holds(v));
    if (view.bits) {
      ASSERT_EQ(view.occupied(v), dense.get(v) != 0);
      continue;
    }
    const Index3 lo = view.free_lo, hi = view.free_hi;
    ++boxes;
    ASSERT_TRUE((v.array() >= lo.array()).all() && (v.array() <= hi.array()).all());
    for (int z = std::max(lo.z(), 0); z <= std::min(hi.z(), dense.dims().z() - 1); ++z)
      for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), dense.dims().y() - 1); ++y)
        for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), dense.dims().x() - 1); ++x)
          ASSERT_EQ(dense.get(Index3(x, y, z)), 0) << r;
  }
  EXPECT_GT(boxes, 100);
}

TEST(SightWalk, AgreesWithOneWayOnLongRaysThroughSparseWorlds) {
  // Few scattered points over 40 m: most 8^3 blocks are free, so the block jumps are exercised.
  std::mt19937_64 rng(99);
  long long blocked = 0, rays = 0, one_way_visits = 0, target_visits = 0;
  for (int world = 0; world < 4; ++world) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 300; ++i) pts.push_back(random_point(rng, Vec3(0, 0, 0), Vec3(40, 30, 20)));
    for (double y = 5; y < 25; y += 0.1)
      for (double z = 2; z < 18; z += 0.1) pts.emplace_back(20.0 + 0.05 * world, y, z);
    const VoxelGrid dense = occupancy_grid(pts, 0.2);
    const SparseOccupancy sparse = SparseOccupancy::of_points(pts, 0.2);
    for (int r = 0; r < 2500; ++r, ++rays) {
      const Vec3 eye = random_point(rng, Vec3(-10, -10, -10), Vec3(50, 40, 30));
      const Vec3 target = pts[rng() % pts.size()];
      const bool reference = line_of_sight(dense, eye, target);
      ASSERT_EQ(line_of_sight_one_way(sparse, eye, target, &one_way_visits), reference) << world << " " << r;
      ASSERT_EQ(line_of_sight_from_target(sparse, eye, target, 0.0, &target_visits), reference) << world << " " << r;
      blocked += !reference;
    }
  }
  EXPECT_GT(blocked, rays / 10);
  EXPECT_LT(blocked, rays - rays / 10);
  EXPECT_LT(target_visits * 2, one_way_visits);  // the block jumps skip most free voxels
}

TEST(SightWalk, AgreesWithOneWayOnRandomRaysThroughRandomWorlds) {
  std::mt19937_64 rng(2024);
  long long one_way_visits = 0, target_visits = 0, blocked = 0, rays = 0;
  for (int world = 0; world < 20; ++world) {
    const auto pts = random_world(rng, 200 + 100 * world);
    const VoxelGrid dense = occupancy_grid(pts, 0.2);
    const SparseOccupancy sparse = SparseOccupancy::of_points(pts, 0.2);
    for (int r = 0; r < 500; ++r, ++rays) {
      // Eyes around and inside the world (some outside the grid), targets on the cloud or anywhere.
      const Vec3 eye = random_point(rng, Vec3(-4, -4, -3), Vec3(10, 9, 7));
      const Vec3 target = r % 2 ? pts[rng() % pts.size()] : random_point(rng, Vec3(0, 0, 0), Vec3(6, 5, 4));
      const bool reference = line_of_sight(dense, eye, target);
      ASSERT_EQ(line_of_sight_one_way(dense, eye, target, &one_way_visits), reference) << world << " " << r;
      ASSERT_EQ(line_of_sight_from_target(sparse, eye, target, 0.0, &target_visits), reference) << world << " " << r;
      blocked += !reference;
    }
  }
  // Both outcomes are exercised, and the walk from the target never visits more voxels.
  EXPECT_GT(blocked, rays / 10);
  EXPECT_LT(blocked, rays - rays / 10);
  EXPECT_LE(target_visits, one_way_visits);
}

// An eye with no point within r of it: the walk may end where it enters that ball, and the answers
// stay the reference's. Eyes at every distance from the cloud, r its exact distance to the nearest
// point (and a little less); the walks that end in the ball visit fewer voxels.
TEST(SightWalk, EyesClearBallEndsTheWalkWithTheSameAnswer) {
  std::mt19937_64 rng(31);
  long long rays = 0, blocked = 0, with_ball = 0, without_ball = 0;
  for (int world = 0; world < 6; ++world) {
    const auto pts = random_world(rng, 150 + 80 * world);
    const VoxelGrid dense = occupancy_grid(pts, 0.2);
    const SparseOccupancy sparse = SparseOccupancy::of_points(pts, 0.2);
    for (int r = 0; r < 400; ++r, ++rays) {
      const Vec3 eye = random_point(rng, Vec3(-6, -6, -5), Vec3(12, 11, 9));
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec3& p : pts) nearest = std::min(nearest, (p - eye).norm());
      const Vec3 target = pts[rng() % pts.size()];
      const bool reference = line_of_sight(dense, eye, target);
      for (const double clear : {nearest, 0.9 * nearest}) {
        long long visits = 0;
        ASSERT_EQ(line_of_sight_from_target(sparse, eye, target, clear, &visits), reference) << world << " " << r;
        with_ball += clear == nearest ? visits : 0;
      }
      line_of_sight_from_target(sparse, eye, target, 0.0, &without_ball);
      blocked += !reference;
    }
  }
  EXPECT_GT(blocked, rays / 10);
  EXPECT_LT(blocked, rays - rays / 10);
  EXPECT_LT(with_ball, without_ball);
}

TEST(SightWalk, OccluderNearTheTargetStopsTheBackwardWalkEarly) {
  // A wall 0.6 m in front of the target, 10 m from the eye.
  std::vector<Vec3> pts;
  for (double y = -1; y <= 1; y += 0.1)
    for (double z = -1; z <= 1; z += 0.1) pts.emplace_back(9.9, y, z);
  const Vec3 target(10.5, 0.05, 0.05);
  pts.push_back(target);
  const VoxelGrid occ = occupancy_grid(pts, 0.2);
  long long one = 0, two = 0;
  EXPECT_FALSE(line_of_sight_one_way(occ, Vec3(0.05, 0.05, 0.05), target, &one));
  EXPECT_FALSE(line_of_sight_from_target(SparseOccupancy::of_grid(occ), Vec3(0.05, 0.05, 0.05), target, 0.0, &two));
  EXPECT_GT(one, 40);
  EXPECT_LE(two, 4);
}

}  // namespace
}  // namespace fcplan
