// The lattice search behind every detour (src/planning/lattice_search.hpp, internal to the
// library): A* against a brute-force Dijkstra with the same moves, on random worlds of blocked
// cells, some with an end in a pocket or sealed in a shell. The search starts at the more
// closed-in end, so both directions run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>

#include "../../src/planning/lattice_search.hpp"

namespace fcplan {
namespace {

// Whether the move a -> b (a 26-neighbour step) is allowed: every cell of the box it spans other
// than a is free, and inside [lo, hi]; s and g count as free.
bool move_allowed(const VoxelGrid& blocked, const Index3& lo, const Index3& hi, const Index3& s, const Index3& g,
                  const Index3& a, const Index3& b) {
  const Index3 d = b - a;
  if (d.cwiseAbs().maxCoeff() != 1) return false;
  for (int z = std::min(0, d.z()); z <= std::max(0, d.z()); ++z)
    for (int y = std::min(0, d.y()); y <= std::max(0, d.y()); ++y)
      for (int x = std::min(0, d.x()); x <= std::max(0, d.x()); ++x) {
        const Index3 c = a + Index3(x, y, z);
        if (c == a) continue;
        if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) return false;
        if (c != s && c != g && blocked.inside(c) && blocked.get(c) != 0) return false;
      }
  return true;
}

double path_length(const std::vector<Index3>& path) {
  double sum = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) sum += (path[k] - path[k - 1]).cast<double>().norm();
  return sum;
}

// The oracle: Dijkstra over every cell of the box, every allowed move; infinity when g is not reached.
double dijkstra(const VoxelGrid& blocked, const Index3& lo, const Index3& hi, const Index3& s, const Index3& g) {
  const Index3 dims = hi - lo + Index3::Ones();
  const auto id = [&](const Index3& c) {
    return static_cast<std::size_t>(((c.z() - lo.z()) * dims.y() + (c.y() - lo.y())) * dims.x() + (c.x() - lo.x()));
  };
  std::vector<double> dist(static_cast<std::size_t>(dims.prod()), INFINITY);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  std::vector<Index3> cell_of(dist.size());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) cell_of[id({x, y, z})] = Index3(x, y, z);
  dist[id(s)] = 0.0;
  open.push({0.0, id(s)});
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > dist[k]) continue;
    const Index3 a = cell_of[k];
    if (a == g) return d;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const Index3 b = a + Index3(x, y, z);
          if (b == a || !move_allowed(blocked, lo, hi, s, g, a, b)) continue;
          const double nd = d + Index3(x, y, z).cast<double>().norm();
          if (nd < dist[id(b)]) {
            dist[id(b)] = nd;
            open.push({nd, id(b)});
          }
        }
  }
  return INFINITY;
}

TEST(LatticeSearch, AStarFindsShortestPathsInRandomWorlds) {
  std::mt19937_64 rng(5);
  int found = 0, none = 0, pockets = 0, from_goal = 0, from_start = 0;
  for (int world = 0; world < 40; ++world) {
    VoxelGrid blocked(Aabb{Vec3::Zero(), Vec3(15.5, 11.5, 7.5)}, 1.0, 0.0);  // 17 x 13 x 9 cells
    const Index3 dims = blocked.dims();
    const double density = 0.15 + 0.25 * static_cast<double>(world % 5) / 4.0;
    for (std::size_t k = 0; k < blocked.size(); ++k)
      if (std::uniform_real_distribution<double>(0, 1)(rng) < density) blocked.data()[k] = 1;
    // A cup around one end in some worlds: the pocket a one-way search toward it has to flood.
    const auto cell = [&] {
      return Index3(static_cast<int>(rng() % dims.x()), static_cast<int>(rng() % dims.y()), static_cast<int>(rng() % dims.z()));
    };
    const Index3 s = cell();
    Index3 g = cell();
    if (world % 4 == 1)  // the shell below must lie inside the grid
      g = g.cwiseMax(Index3::Constant(2)).cwiseMin(dims - Index3::Constant(3));
    if (world % 3 != 1) {  // around g, or (world % 3 == 2) around s
      ++pockets;
      const Index3 centre = world % 3 == 0 ? g : s;
      for (int z = -3; z <= 3; ++z)
        for (int y = -3; y <= 3; ++y)
          for (int x = -3; x <= 3; ++x) {
            const Index3 c = centre + Index3(x, y, z);
            if (blocked.inside(c) && std::max({std::abs(x), std::abs(y), std::abs(z)}) == 3 && z < 3) blocked.set(c, 1);
          }
    }
    // A closed shell around g in others: no path unless s is inside it too.
    if (world % 4 == 1)
      for (int z = -2; z <= 2; ++z)
        for (int y = -2; y <= 2; ++y)
          for (int x = -2; x <= 2; ++x) {
            const Index3 c = g + Index3(x, y, z);
            if (std::max({std::abs(x), std::abs(y), std::abs(z)}) == 2 && blocked.inside(c)) blocked.set(c, 1);
          }
    // The box: the grid and a rim of one cell (outside the grid is free).
    const Index3 lo = -Index3::Ones(), hi = dims;
    const double oracle = dijkstra(blocked, lo, hi, s, g);
    bool reversed = false;
    const std::vector<Index3> path = detail::lattice_astar(blocked, nullptr, lo, hi, s, g, &reversed);
    ++(reversed ? from_goal : from_start);
    if (!std::isfinite(oracle)) {
      ++none;
      EXPECT_TRUE(path.empty()) << "world " << world;
      continue;
    }
    ++found;
    ASSERT_FALSE(path.empty()) << "world " << world;
    EXPECT_EQ(path.front(), s);
    EXPECT_EQ(path.back(), g);
    for (std::size_t k = 1; k < path.size(); ++k)
      ASSERT_TRUE(move_allowed(blocked, lo, hi, s, g, path[k - 1], path[k])) << "world " << world << " step " << k;
    EXPECT_NEAR(path_length(path), oracle, 1e-3) << "world " << world;
  }
  EXPECT_GT(found, 15);
  EXPECT_GT(none, 2);
  EXPECT_GT(pockets, 20);
  EXPECT_GT(from_goal, 8);
  EXPECT_GT(from_start, 8);
}

// One memory reused by search after search (as each thread's is in SafeSpace: cells and rows of
// blocked flags stamped per search) gives the very paths that fresh memory gives: boxes that grow
// and shrink, searches cut off by a pop limit in between (they leave cells and rows of their own
// stamp behind), and the stamp's wrap-around.
TEST(LatticeSearch, ReusedMemoryGivesTheSamePathsAsFreshMemory) {
  std::mt19937_64 rng(23);
  detail::AstarScratch memory;
  int found = 0, cut = 0;
  for (int world = 0; world < 40; ++world) {
    const int side = 8 + static_cast<int>(rng() % 18);
    VoxelGrid blocked(Aabb{Vec3::Zero(), Vec3::Constant(side - 0.5)}, 1.0, 0.0);
    std::bernoulli_distribution wall(0.3);
    for (int z = 0; z < side; ++z)
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
          if (wall(rng)) blocked.set({x, y, z}, 1);
    std::uniform_int_distribution<int> at(0, side - 1);
    if (world == 20) memory.stamp = (1u << 24) - 3;  // the next searches cross the wrap-around
    for (int q = 0; q < 6; ++q) {
      const Index3 s(at(rng), at(rng), at(rng)), g(at(rng), at(rng), at(rng));
      // Sometimes a window around the ends, else the grid with its rim.
      Index3 lo = -Index3::Ones(), hi = blocked.dims();
      if (q % 2 == 1) {
        lo = (s.cwiseMin(g) - Index3::Constant(2)).cwiseMax(lo);
        hi = (s.cwiseMax(g) + Index3::Constant(2)).cwiseMin(hi);
      }
      const long limit = q % 3 == 2 ? 40 : 0;
      bool over_fresh = false, over_reused = false;
      const std::vector<Index3> fresh = detail::lattice_astar(blocked, nullptr, lo, hi, s, g, nullptr, limit, &over_fresh);
      const std::vector<Index3> reused =
          detail::lattice_astar(blocked, nullptr, lo, hi, s, g, nullptr, limit, &over_reused, &memory);
      ASSERT_EQ(reused, fresh) << "world " << world << " query " << q;
      ASSERT_EQ(over_reused, over_fresh) << "world " << world << " query " << q;
      found += !fresh.empty();
      cut += over_fresh;
    }
  }
  EXPECT_LT(memory.stamp, 1000u);  // it wrapped
  EXPECT_GT(found, 60);
  EXPECT_GT(cut, 10);
}

TEST(LatticeSearch, EnclosureCountsTheDirectionsThatMeetABlockedCell) {
  VoxelGrid blocked(Aabb{Vec3::Zero(), Vec3(20.5, 20.5, 20.5)}, 1.0, 0.0);
  const Index3 c(10, 10, 10);
  EXPECT_EQ(detail::lattice_enclosure(blocked, nullptr, c), 0);
  blocked.set(c + Index3(8, 0, 0), 1);  // within reach along +x
  blocked.set(c + Index3(0, 9, 0), 1);  // beyond reach along +y
  blocked.set(c + Index3(-3, -3, -3), 1);  // on the diagonal
  EXPECT_EQ(detail::lattice_enclosure(blocked, nullptr, c), 2);
  VoxelGrid also(Aabb{Vec3::Zero(), Vec3(20.5, 20.5, 20.5)}, 1.0, 0.0);
  also.set(c + Index3(0, 0, -1), 1);
  EXPECT_EQ(detail::lattice_enclosure(blocked, &also, c), 3);
  // Outside the grid (free), looking in: the ray along +x meets the cell 5 steps on.
  VoxelGrid small(Aabb{Vec3::Zero(), Vec3(8.5, 8.5, 8.5)}, 1.0, 0.0);
  small.set(Index3(2, 4, 4), 1);
  EXPECT_EQ(detail::lattice_enclosure(small, nullptr, Index3(-3, 4, 4)), 1);
  // A cell in a closed shell: every direction.
  for (int z = -2; z <= 2; ++z)
    for (int y = -2; y <= 2; ++y)
      for (int x = -2; x <= 2; ++x)
        if (std::max({std::abs(x), std::abs(y), std::abs(z)}) == 2) blocked.set(c + Index3(x, y, z), 1);
  EXPECT_EQ(detail::lattice_enclosure(blocked, nullptr, c), 26);
}

}  // namespace
}  // namespace fcplan
