#include <gtest/gtest.h>

#include <random>
#include <set>

#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan {
namespace {

std::vector<Index3> traversed(const VoxelGrid& g, const Vec3& a, const Vec3& b) {
  std::vector<Index3> out;
  traverse_segment(g, a, b, [&](const Index3& i) {
    out.push_back(i);
    return true;
  });
  return out;
}

struct Less {
  bool operator()(const Index3& a, const Index3& b) const {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }
};

// Oracle: the voxels hit by dense sampling of the segment must all be in the traversal, and the
// traversal must be a 6-connected chain from a's voxel to b's voxel.
TEST(VoxelTraversal, MatchesDenseSamplingOnRandomSegments) {
  Aabb box{Vec3(-5, -5, -5), Vec3(5, 5, 5)};
  for (double res : {0.2, 0.4, 1.0}) {
    VoxelGrid g(box, res, 0.0);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-5, 5);
    for (int trial = 0; trial < 300; ++trial) {
      const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
      const auto cells = traversed(g, a, b);
      ASSERT_FALSE(cells.empty());
      EXPECT_EQ(cells.front(), g.index_of(a));
      EXPECT_EQ(cells.back(), g.index_of(b));
      for (std::size_t i = 1; i < cells.size(); ++i) EXPECT_EQ((cells[i] - cells[i - 1]).cwiseAbs().sum(), 1);
      std::set<Index3, Less> got(cells.begin(), cells.end());
      const int n = 20000;
      int missing = 0;
      for (int s = 0; s <= n; ++s) {
        const Index3 c = g.index_of(a + (b - a) * (double(s) / n));
        if (!got.count(c)) ++missing;
      }
      // Samples landing exactly on an edge may round either way; allow a tiny number.
      EXPECT_LE(missing, 2) << "res " << res << " trial " << trial;
    }
  }
}

TEST(VoxelTraversal, StopsWhenVisitorSaysSo) {
  VoxelGrid g(Aabb{Vec3::Zero(), Vec3(10, 1, 1)}, 1.0, 0.0);
  int visits = 0;
  const bool done = traverse_segment(g, Vec3(0.5, 0.5, 0.5), Vec3(9.5, 0.5, 0.5), [&](const Index3& i) {
    ++visits;
    return i.x() < 3;
  });
  EXPECT_FALSE(done);
  EXPECT_EQ(visits, 4);
}

TEST(VoxelGrid, InflationIsConservative) {
  VoxelGrid g(Aabb{Vec3::Zero(), Vec3(4, 4, 4)}, 0.4, 0.0);
  g.set(Index3(5, 5, 5), 1);
  const VoxelGrid inf = g.inflated(0.3);
  int count = 0;
  for (auto v : inf.data()) count += v;
  EXPECT_EQ(count, 27);  // any voxel touching the occupied one is within 0.3 m of it
  EXPECT_EQ(g.inflated(0.5).get(Index3(7, 5, 5)), 1);
  EXPECT_EQ(g.inflated(0.5).get(Index3(7, 7, 5)), 0);
}

// The drone radius at 0.4 m inflates by the whole 3 x 3 x 3 cube: the box dilation against brute
// force on random grids, voxels on the faces and values other than 1 kept as they are.
TEST(VoxelGrid, CubeInflationIsTheBruteForceDilation) {
  std::mt19937 rng(19);
  for (int world = 0; world < 5; ++world) {
    VoxelGrid g(Aabb{Vec3::Zero(), Vec3(4.9 + world, 4.1, 3.3)}, 0.4, 0.0);
    for (auto& v : g.data()) v = rng() % 100 < 4 ? static_cast<std::uint8_t>(1 + rng() % 2) : 0;
    const VoxelGrid inf = g.inflated(0.3);
    const Index3 d = g.dims();
    for (int z = 0; z < d.z(); ++z)
      for (int y = 0; y < d.y(); ++y)
        for (int x = 0; x < d.x(); ++x) {
          const Index3 c(x, y, z);
          std::uint8_t expected = g.get(c);
          for (int k = 0; k < 27 && expected == 0; ++k)
            if (g.get(c + Index3(k % 3 - 1, k / 3 % 3 - 1, k / 9 - 1)) != 0) expected = 1;
          ASSERT_EQ(inf.get(c), expected) << world << " " << x << " " << y << " " << z;
        }
  }
}

TEST(KdTree, MatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Vec3> pts(2000);
  for (auto& p : pts) p = Vec3(u(rng), u(rng), u(rng));
  KdTree tree(pts);
  for (int q = 0; q < 100; ++q) {
    const Vec3 x(u(rng), u(rng), u(rng));
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - x).squaredNorm(), i});
    std::sort(all.begin(), all.end());
    const auto knn = tree.knn(x, 5);
    ASSERT_EQ(knn.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(knn[k].index, all[k].second);
    const auto within = tree.radius(x, 2.0);
    std::size_t expect = 0;
    while (expect < all.size() && all[expect].first <= 4.0) ++expect;
    EXPECT_EQ(within.size(), expect);
  }
  KdTree empty;
  EXPECT_TRUE(empty.knn(Vec3::Zero(), 3).empty());
  EXPECT_TRUE(empty.radius(Vec3::Zero(), 1.0).empty());
  EXPECT_FALSE(empty.any_within(Vec3::Zero(), 1.0));
}

}  // namespace
}  // namespace fcplan
