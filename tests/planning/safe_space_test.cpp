// Safe legs: straight when free, an A* detour around a tube otherwise, never through a blocked voxel.
#include <gtest/gtest.h>

#include <random>

#include "fcplan/planning/safe_space.hpp"
#include "free_space_oracle.hpp"
#include "planning_fixtures.hpp"

namespace fcplan {
namespace {

// The shortest way around a disc of radius r between two points at distance d on opposite sides:
// two tangents and the arc between them.
double around_disc(double d, double r) {
  return 2.0 * std::sqrt(d * d - r * r) + r * (std::numbers::pi - 2.0 * std::acos(r / d));
}

TEST(SafeSpace, StraightWhenFreeDetourWhenBlocked) {
  const auto scene = scenes::cylinder();
  const VoxelMap map = test::map_of(scene, 0.4, 0.3);
  const SafeSpace space(map);
  // Beside the cylinder: straight.
  const Leg free = space.leg(Vec3(5.5, -3, 8), Vec3(5.5, 3, 8));
  EXPECT_FALSE(free.searched);
  EXPECT_TRUE(free.via.empty());
  EXPECT_DOUBLE_EQ(free.length_m, 6.0);
  // Across it at mid height: around, close to the true shortest way around the inflated tube
  // (radius 1.5 m + 0.3 m, plus up to one voxel diagonal of rounding).
  const Vec3 a(5.5, 0, 8), b(-5.5, 0, 8);
  const Leg around = space.leg(a, b);
  EXPECT_TRUE(around.searched);
  EXPECT_TRUE(around.reachable);
  ASSERT_FALSE(around.via.empty());
  EXPECT_GT(around.length_m, around_disc(5.5, 1.8));
  EXPECT_LT(around.length_m, 1.05 * around_disc(5.5, 1.8 + 0.4 * std::sqrt(3.0)));
  std::vector<Vec3> pts{a};
  pts.insert(pts.end(), around.via.begin(), around.via.end());
  pts.push_back(b);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    EXPECT_TRUE(space.segment_free(pts[i], pts[i + 1])) << i;
    length += (pts[i + 1] - pts[i]).norm();
  }
  EXPECT_NEAR(length, around.length_m, 1e-9);
}

// A wall 20 m wide and 10 m tall standing on the ground at z = 0, with no points below it (a
// cloud cropped at the ground): between its two sides, close to the ground, the shortest detour
// runs under it. With the flight floor it must go over or round, through voxel centres at or above
// the floor.
TEST(SafeSpace, DetoursKeepAboveTheFloor) {
  VoxelMap map;
  std::vector<Vec3> wall;
  for (double x = -10.0; x <= 10.0; x += 0.1)
    for (double z = 0.0; z <= 10.0; z += 0.1) wall.emplace_back(x, 0.0, z);
  map.occupied = VoxelGrid(bounds_of(wall), 0.4, 3.0);
  map.occupied.mark_points(wall);
  map.inflated = map.occupied.inflated(0.3);
  const Vec3 a(0.0, -2.0, 1.0), b(0.0, 2.0, 1.0);
  const Leg under = SafeSpace(map).leg(a, b);
  ASSERT_TRUE(under.reachable);
  double lowest = 1.0;
  for (const Vec3& v : under.via) lowest = std::min(lowest, v.z());
  EXPECT_LT(lowest, 0.0) << "the world no longer tempts the search under the wall";
  EXPECT_LT(under.length_m, 8.0);
  const double floor_z = 0.8;
  const SafeSpace space(map, floor_z);
  const Leg leg = space.leg(a, b);
  ASSERT_TRUE(leg.reachable);
  ASSERT_FALSE(leg.via.empty());
  for (const Vec3& v : leg.via) EXPECT_GE(v.z(), floor_z - 1e-9) << v.transpose();
  EXPECT_GT(leg.length_m, 18.0);  // over (2 x 9.3 m) or round the wall's end (2 x 10.2 m)
  // An end below the floor can still be left and reached (a start below the ground plane), and
  // that leg goes no lower than the end's own voxel.
  const Vec3 low_end(0.0, -2.0, -1.0);
  const Leg low = space.leg(low_end, b);
  ASSERT_TRUE(low.reachable);
  for (const Vec3& v : low.via) EXPECT_GE(v.z(), low_end.z() - map.inflated.resolution() - 1e-9);  // a coarse half cell
}

TEST(SafeSpace, InternalVoxelsAreBlockedAndEnclosedGoalsUnreachable) {
  const auto scene = scenes::cylinder();
  VoxelMap map = test::map_of(scene, 0.4, 0.3);
  const SafeSpace space(map);
  EXPECT_TRUE(space.blocked(Vec3(0, 0, 8)));  // inside the tube: internal
  // A goal sealed in a box of blocked voxels cannot be reached.
  const Vec3 goal(2.9, 0, 8);
  const Index3 g = map.inflated.index_of(goal);
  for (int z = -2; z <= 2; ++z)
    for (int y = -2; y <= 2; ++y)
      for (int x = -2; x <= 2; ++x)
        if (std::max({std::abs(x), std::abs(y), std::abs(z)}) == 2) map.inflated.set(g + Index3(x, y, z), 1);
  ASSERT_TRUE(map.inflated.inside(g));
  const SafeSpace sealed(map);
  const Leg leg = sealed.leg(Vec3(5.5, 0, 8), goal);
  EXPECT_TRUE(leg.searched);
  EXPECT_FALSE(leg.reachable);
  // The failure labelled the free components: the next pair into the box fails the same way
  // (without a search), and pairs outside it still find their detours.
  EXPECT_FALSE(sealed.leg(Vec3(-5.5, 0, 8), goal).reachable);
  EXPECT_FALSE(sealed.leg(goal, Vec3(0, 5.5, 3)).reachable);
  EXPECT_TRUE(sealed.leg(Vec3(5.5, 0, 8), Vec3(-5.5, 0, 8)).reachable);
}

// A 12 x 10 x 6 m world at 0.4 m of random slabs and posts, some touching, leaving slots and pockets.
VoxelMap box_world(std::mt19937_64& rng, int boxes = 25) {
  VoxelMap map;
  const Aabb box{Vec3::Zero(), Vec3(12, 10, 6)};
  map.inflated = VoxelGrid(box, 0.4, 0.0);
  map.internal = VoxelGrid(box, 0.4, 0.0);
  const Index3 d = map.inflated.dims();
  for (int k = 0; k < boxes; ++k) {
    const Index3 lo(static_cast<int>(rng() % d.x()), static_cast<int>(rng() % d.y()), static_cast<int>(rng() % d.z()));
    const Index3 size(1 + static_cast<int>(rng() % 8), 1 + static_cast<int>(rng() % 8), 1 + static_cast<int>(rng() % 6));
    for (int z = lo.z(); z < std::min(d.z(), lo.z() + size.z()); ++z)
      for (int y = lo.y(); y < std::min(d.y(), lo.y() + size.y()); ++y)
        for (int x = lo.x(); x < std::min(d.x(), lo.x() + size.x()); ++x) map.inflated.set({x, y, z}, 1);
  }
  return map;
}

// An end just above the floor whose voxel lies in the layer below the floor's (the floor in the
// upper half of a voxel), a slab right above that voxel and a wall between the ends: from a voxel
// in a blocked row only a straight climb is left, and the slab cuts it off. The search on the
// map's lattice may then use the end's own layer, whose centres lie under the floor by less than
// half a voxel.
TEST(SafeSpace, AnEndJustAboveTheFloorWithASlabOverItIsReached) {
  VoxelMap map;
  map.inflated = VoxelGrid(Aabb{Vec3::Zero(), Vec3(8, 4, 4)}, 0.4, 0.0);
  map.internal = VoxelGrid(Aabb{Vec3::Zero(), Vec3(8, 4, 4)}, 0.4, 0.0);
  const Index3 d = map.inflated.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y) map.inflated.set({10, y, z}, 1);  // a wall across the grid at x = 4 m
  const double floor_z = 1.5;  // layer 3 spans 1.2-1.6 m, its centre 1.4 m below the floor
  const Vec3 a(1.0, 2.0, 1.55), b(7.0, 2.0, 1.55);
  const Index3 ia = map.inflated.index_of(a);
  ASSERT_EQ(ia.z(), 3);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) map.inflated.set(ia + Index3(dx, dy, 1), 1);  // the slab
  const SafeSpace space(map, floor_z);
  const Leg leg = space.leg(a, b);
  ASSERT_TRUE(leg.reachable);
  for (const Vec3& v : leg.via) EXPECT_GE(v.z(), floor_z - 0.2 - 1e-9) << v.transpose();
}

// Random worlds, a floor at a random height and ends anywhere at or above it: no detour, whether
// found on the coarse lattice (whose cells of ends near the floor can lie a layer below it), mended
// or searched on the map's, passes below the floor by more than its ends' own voxels allow.
TEST(SafeSpace, DetoursInRandomWorldsKeepAboveTheFloor) {
  std::mt19937_64 rng(23);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int detours = 0;
  for (int world = 0; world < 6; ++world) {
    const VoxelMap map = box_world(rng);
    const double floor_z = uniform(-0.5, 3.0);
    const SafeSpace space(map, floor_z);
    for (int pair = 0; pair < 100; ++pair) {
      Vec3 end[2];
      for (Vec3& e : end)  // every other pair with its ends just above the floor
        do e = Vec3(uniform(0, 12), uniform(0, 10), uniform(floor_z, pair % 2 ? floor_z + 0.8 : 6.0));
        while (space.blocked(e));
      const Leg leg = space.leg(end[0], end[1]);
      if (!leg.reachable) continue;
      detours += leg.searched;
      for (const Vec3& v : leg.via)
        EXPECT_GE(v.z(), floor_z - 0.5 * map.inflated.resolution() - 1e-9)
            << "world " << world << " pair " << pair << " floor " << floor_z << " via " << v.transpose();
    }
  }
  EXPECT_GT(detours, 200);
}

// Random worlds of blocked boxes, ends at free voxel centres: every leg is free segment by segment
// (whether the coarse lattice's path was kept as it is, mended hop by hop on the map's lattice, or
// replaced by a search on the map's), and reachable exactly when the ends share a free component.
TEST(SafeSpace, LegsInRandomBoxWorldsAreFreeAndFoundWhenConnected) {
  std::mt19937_64 rng(11);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int legs = 0, detours = 0;
  for (int world = 0; world < 6; ++world) {
    const VoxelMap map = box_world(rng);
    // The oracle: free components, 6-connected, the outside of the grid one of them.
    const auto oracle = test::free_components(map.inflated, [&](const Index3& c) { return map.inflated.get(c) == 0; });
    const auto component = [&](const Vec3& p) {
      const int l = oracle.label[map.inflated.linear(map.inflated.index_of(p))];
      return oracle.outside[l] ? -1 : l;
    };
    const SafeSpace space(map);
    for (int pair = 0; pair < 40; ++pair) {
      // Ends beside a blocked voxel, mostly: there the coarse lattice's cell of an end is blocked and
      // the hop out of it needs mending.
      const auto beside_a_wall = [&](const Vec3& e) {
        for (int axis = 0; axis < 3; ++axis)
          for (double step : {-0.4, 0.4})
            if (space.blocked(Vec3(e + step * Vec3::Unit(axis)))) return true;
        return false;
      };
      Vec3 end[2];
      for (Vec3& e : end)
        do e = map.inflated.centre_of(map.inflated.index_of(Vec3(uniform(0, 12), uniform(0, 10), uniform(0, 6))));
        while (space.blocked(e) || (pair % 4 != 0 && !beside_a_wall(e)));
      const Leg leg = space.leg(end[0], end[1]);
      ++legs;
      detours += leg.searched;
      ASSERT_EQ(leg.reachable, component(end[0]) == component(end[1])) << "world " << world << " pair " << pair;
      if (!leg.reachable) continue;
      std::vector<Vec3> pts{end[0]};
      pts.insert(pts.end(), leg.via.begin(), leg.via.end());
      pts.push_back(end[1]);
      for (std::size_t i = 0; i + 1 < pts.size(); ++i)
        EXPECT_TRUE(space.segment_free(pts[i], pts[i + 1])) << "world " << world << " pair " << pair << " hop " << i;
      EXPECT_GE(leg.length_m, (end[1] - end[0]).norm() - 1e-9);
    }
  }
  EXPECT_GT(detours, legs / 4) << "too few blocked pairs: the worlds test nothing";
}

// Skipping the coarse search between ends in different coarse components never changes a leg: each
// pair's leg from a space that has labelled them (after its first failed coarse search) equals the
// leg from a fresh space, which still runs every coarse search.
TEST(SafeSpace, CoarseComponentsNeverChangeALeg) {
  std::mt19937_64 rng(23);
  int labelled_worlds = 0, compared = 0;
  for (int world = 0; world < 8; ++world) {
    const VoxelMap map = box_world(rng, 45);  // denser than above: more pockets the coarse lattice closes
    const SafeSpace warm(map);
    std::vector<std::pair<Vec3, Vec3>> pairs;
    for (int pair = 0; pair < 60; ++pair) {
      Vec3 end[2];
      for (Vec3& e : end)
        do e = map.inflated.centre_of(map.inflated.index_of(Vec3(rng() % 120 / 10.0, rng() % 100 / 10.0, rng() % 60 / 10.0)));
        while (warm.blocked(e));
      pairs.emplace_back(end[0], end[1]);
      warm.detour(end[0], end[1]);
    }
    if (!warm.coarse_components_labelled()) continue;
    ++labelled_worlds;
    for (const auto& [a, b] : pairs) {
      const SafeSpace fresh(map);
      const Leg x = warm.detour(a, b), y = fresh.detour(a, b);
      ASSERT_EQ(x.reachable, y.reachable);
      ASSERT_EQ(x.via.size(), y.via.size());
      for (std::size_t i = 0; i < x.via.size(); ++i) EXPECT_EQ(x.via[i], y.via[i]);
      EXPECT_EQ(x.length_m, y.length_m);
      ++compared;
    }
  }
  EXPECT_GE(labelled_worlds, 3) << "too few worlds where a coarse search fails: the test tests nothing";
  EXPECT_GT(compared, 0);
}

// A search that runs past SafeSpace::kPopsBeforeLabelling cells asks the free components: when the
// ends are separated it stops there (unreachable, as the whole search would say); when they are
// not, it runs to the end and the leg is found. 48 x 48 x 24 m of free space at 0.4 m.
TEST(SafeSpace, LongSearchesAskTheComponentsAndKeepTheirAnswer) {
  const auto world = [] {
    VoxelMap map;
    map.inflated = VoxelGrid(Aabb{Vec3::Zero(), Vec3(47.9, 47.9, 23.9)}, 0.4, 0.0);
    return map;
  };
  const auto shell = [](VoxelGrid& grid, const Index3& c, const Index3* hole) {
    for (int z = -3; z <= 3; ++z)
      for (int y = -3; y <= 3; ++y)
        for (int x = -3; x <= 3; ++x)
          if (std::max({std::abs(x), std::abs(y), std::abs(z)}) == 3 && !(hole && Index3(x, y, z) == *hole))
            grid.set(c + Index3(x, y, z), 1);
  };
  const Index3 s(30, 60, 30), g(90, 60, 30);
  {
    // s in a cup whose one-voxel mouth lies off all 26 lattice directions (so it looks as closed in
    // as g, sealed in a shell, and the search starts at s and floods the world through the mouth).
    VoxelMap map = world();
    const Index3 mouth(3, 1, 2);
    shell(map.inflated, s, &mouth);
    shell(map.inflated, g, nullptr);
    const SafeSpace space(map);
    const Leg leg = space.detour(map.inflated.centre_of(s), map.inflated.centre_of(g));
    EXPECT_FALSE(leg.reachable);
    EXPECT_GE(space.long_searches(), 1);
  }
  {
    // A closed room (outside the grid all is free, so the walls keep the search inside) split by a
    // wall whose only hole is in a far corner: the search floods s's half first.
    VoxelMap map = world();
    const Index3& d = map.inflated.dims();
    for (int z = 0; z < d.z(); ++z)
      for (int y = 0; y < d.y(); ++y)
        for (int x = 0; x < d.x(); ++x) {
          const bool outer = x == 0 || y == 0 || z == 0 || x == d.x() - 1 || y == d.y() - 1 || z == d.z() - 1;
          const bool split = x == 60 && !(y >= 110 && y < 114 && z >= 50 && z < 54);
          if (outer || split) map.inflated.set(Index3(x, y, z), 1);
        }
    const SafeSpace space(map);
    const Vec3 a = map.inflated.centre_of(s), b = map.inflated.centre_of(g);
    const Leg leg = space.detour(a, b);
    ASSERT_TRUE(leg.reachable);
    EXPECT_GE(space.long_searches(), 1);
    std::vector<Vec3> pts{a};
    pts.insert(pts.end(), leg.via.begin(), leg.via.end());
    pts.push_back(b);
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) EXPECT_TRUE(space.segment_free(pts[i], pts[i + 1])) << i;
    // Through the hole: at least from s to the hole's centre and on to g.
    const Vec3 hole = map.inflated.centre_of(Index3(60, 112, 52));
    EXPECT_GE(leg.length_m, (hole - a).norm() + (b - hole).norm() - 2.0);
  }
}

}  // namespace
}  // namespace fcplan
