// The greedy set cover's parts against brute force: the array frustum test against
// Camera::in_frustum point for point, and the lazy cover's picks against the exact gains of every
// candidate, recounted after every pick (the plain greedy's choice).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fcplan/geometry/sight_walk.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/visibility.hpp"
#include "fcplan/geometry/voxel_grid.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/viewpoints/lazy_cover.hpp"
#include "fcplan/viewpoints/visibility_sets.hpp"

namespace fcplan {
namespace {

Vec3 uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return Vec3(d(rng), d(rng), d(rng));
}

// Points in view, out of view, and on (or a rounding away from) each of the frustum's boundaries:
// the four side planes and the range sphere.
TEST(FrustumTest, InViewAgreesWithCameraInFrustumPointForPoint) {
  CameraConfig cc;
  cc.hfov_deg = 75;
  cc.vfov_deg = 55;
  cc.max_range_m = 11;
  const Camera camera(cc);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-3.2, 3.2), unit(0.0, 1.0);
  long in = 0, out = 0;
  for (int pose = 0; pose < 200; ++pose) {
    const Vec3 eye = uniform(rng, -20, 20);
    const CameraFrame f = CameraFrame::of(0.5 * angle(rng), angle(rng));
    const FrustumTest test(camera, f, eye);
    PointArrays pts;
    for (int k = 0; k < 400; ++k) {
      const double depth = 12.0 * unit(rng);
      const double sh = (2 * unit(rng) - 1) * camera.tan_half_hfov(), sv = (2 * unit(rng) - 1) * camera.tan_half_vfov();
      Vec3 p;
      switch (k % 4) {
        case 0: p = eye + uniform(rng, -12, 12); break;                                            // anywhere
        case 1: p = eye + depth * (f.forward + (k % 8 < 4 ? 1 : -1) * camera.tan_half_hfov() * f.left + sv * f.up); break;  // side planes
        case 2: p = eye + depth * (f.forward + sh * f.left + (k % 8 < 4 ? 1 : -1) * camera.tan_half_vfov() * f.up); break;  // top, bottom
        default: p = eye + cc.range() * (f.forward + sh * f.left + sv * f.up).normalized(); break;                       // range
      }
      pts.push_back(p);
    }
    // In runs of 1 to 64 points within a word, from any offset, so that groups of 4 meet runs of
    // every alignment and length.
    const std::size_t n_points = pts.size();
    pts.pad_groups();
    std::vector<char> mask(n_points, 7);
    for (std::size_t i = 0, n = 1; i < n_points; i += n, n = n % 64 + 1) {
      n = std::min({n, n_points - i, 64 - i % 64});
      const auto lo = static_cast<std::uint32_t>(i), hi = static_cast<std::uint32_t>(i + n);
      const std::uint64_t bits = test.word_bits(pts.x.data(), pts.y.data(), pts.z.data(), lo, hi);
      for (std::uint32_t k = lo; k < hi; ++k) mask[k] = static_cast<char>((bits >> (k % 64)) & 1u);
      const std::uint64_t outside = ~((n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1) << (lo % 64));
      ASSERT_EQ(bits & outside, 0u);
    }
    for (std::size_t i = 0; i < n_points; ++i) {
      const Vec3 p(pts.x[i], pts.y[i], pts.z[i]);
      const bool seen = camera.in_frustum(f, eye, p);
      ASSERT_EQ(test.holds(p.x(), p.y(), p.z()), seen) << "pose " << pose << " point " << i;
      ASSERT_EQ(mask[i], seen ? 1 : 0) << "pose " << pose << " point " << i;
      (seen ? in : out) += 1;
    }
  }
  EXPECT_GT(in, 10000);
  EXPECT_GT(out, 10000);
}

// visible_units against brute force: every unit whose representative is in view and has a line
// of sight by the one-way walk, over random poses around boxes on a plane.
TEST(VisibilityModel, VisibleUnitsAreTheUnitsInViewWithALineOfSight) {
  std::mt19937_64 rng(9);
  std::vector<Vec3> points;
  for (int b = 0; b < 6; ++b) {
    const Vec3 c = uniform(rng, -10, 10).cwiseProduct(Vec3(1, 1, 0.2)) + Vec3(0, 0, 2);
    for (double x = -1.5; x <= 1.5; x += 0.15)
      for (double y = -1.5; y <= 1.5; y += 0.15) {
        points.push_back(c + Vec3(x, y, -1.5));
        points.push_back(c + Vec3(x, y, 1.5));
        points.push_back(c + Vec3(x, -1.5, y));
        points.push_back(c + Vec3(-1.5, x, y));
      }
  }
  Aabb bounds{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
  for (const Vec3& p : points) bounds.min = bounds.min.cwiseMin(p), bounds.max = bounds.max.cwiseMax(p);
  const VoxelGrid lattice(Aabb{bounds.min - Vec3::Constant(0.5), bounds.max + Vec3::Constant(0.5)}, 0.4, 0.0);
  const SurfaceUnits units(points, lattice);
  const SparseOccupancy occlusion = SparseOccupancy::of_points(points, 0.2);
  const VoxelGrid dense = occupancy_grid(points, 0.2);
  CameraConfig cc;
  cc.max_range_m = 11;
  const Camera camera(cc);
  const VisibilityModel visibility(points, units, occlusion, camera);
  std::vector<char> skip(units.size(), 0);
  for (std::size_t u = 0; u < units.size(); u += 7) skip[u] = 1;
  long seen_total = 0;
  int large = 0;  // poses with more than 96 units in view: their walks are split into chunks of 48
  for (int k = 0; k < 60; ++k) {
    Pose pose{uniform(rng, -14, 14).cwiseProduct(Vec3(1, 1, 0.4)) + Vec3(0, 0, 5), 0.0, 0.0};
    look_at(pose.position, uniform(rng, -8, 8).cwiseProduct(Vec3(1, 1, 0.2)) + Vec3(0, 0, 2), pose.pitch_rad, pose.yaw_rad);
    const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
    int in_view = 0;
    for (std::uint32_t u = 0; u < units.size(); ++u) in_view += camera.in_frustum(f, pose.position, points[units.rep(u)]);
    large += in_view > 96;
    for (const bool with_skip : {false, true}) {
      UnitSet expected;
      for (std::uint32_t u = 0; u < units.size(); ++u) {
        const Vec3& p = points[units.rep(u)];
        if ((!with_skip || !skip[u]) && camera.in_frustum(f, pose.position, p) && line_of_sight_one_way(dense, pose.position, p))
          expected.push_back(u);
      }
      ASSERT_EQ(visibility.visible_units(pose, with_skip ? &skip : nullptr), expected) << "pose " << k;
      seen_total += static_cast<long>(expected.size());
    }
  }
  EXPECT_GT(seen_total, 1000);
  EXPECT_GT(large, 5);
}

// The exact gain of every candidate below `pool` given what is covered: the plain greedy's view.
std::vector<std::uint64_t> exact_gains(const std::vector<UnitSet>& seen, std::size_t pool, const SurfaceUnits& units,
                                       const std::vector<char>& covered) {
  std::vector<std::uint64_t> out(pool, 0);
  for (std::size_t i = 0; i < pool; ++i)
    for (std::uint32_t u : seen[i])
      if (!covered[u]) out[i] += units.weight(u);
  return out;
}

// Boxes and a tube on a plane, poses all around: occlusion matters, so frustum bounds are loose.
struct OccludedWorld {
  std::vector<Vec3> points;
  SurfaceUnits units;
  SparseOccupancy occlusion;
  Camera camera;
  std::vector<Pose> poses;

  OccludedWorld() : camera(camera_config()) {
    points = scenes::sample_tubes({{Vec3(0, 0, 0), Vec3(0, 0, 8), 1.5, false, false}}, 0.2);
    std::mt19937_64 rng(7);
    for (int b = 0; b < 3; ++b) {
      const Vec3 c = uniform(rng, -8, 8);
      for (double x = -1.5; x <= 1.5; x += 0.2)
        for (double y = -1.5; y <= 1.5; y += 0.2) {
          points.push_back(Vec3(c.x() + x, c.y() + y, 0.0));
          points.push_back(Vec3(c.x() + x, c.y() + y, 3.0));
          points.push_back(Vec3(c.x() + x, c.y() - 1.5, 0.2 * std::floor(15.0 * (y + 1.5) / 3.0)));
        }
    }
    Aabb bounds{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
    for (const Vec3& p : points) bounds.min = bounds.min.cwiseMin(p), bounds.max = bounds.max.cwiseMax(p);
    const VoxelGrid lattice(Aabb{bounds.min - Vec3::Constant(0.5), bounds.max + Vec3::Constant(0.5)}, 0.4, 0.0);
    units = SurfaceUnits(points, lattice);
    occlusion = SparseOccupancy::of_points(points, 0.2);
    std::uniform_real_distribution<double> d(-14, 14), h(0.5, 10);
    while (poses.size() < 300) {
      const Vec3 eye(d(rng), d(rng), h(rng));
      if (eye.head<2>().norm() < 4.0) continue;
      Pose p{eye, 0.0, 0.0};
      look_at(eye, uniform(rng, -6, 6).cwiseProduct(Vec3(1, 1, 0.5)) + Vec3(0, 0, 3), p.pitch_rad, p.yaw_rad);
      poses.push_back(p);
    }
  }
  static CameraConfig camera_config() {
    CameraConfig cc;
    cc.max_range_m = 11;
    return cc;
  }
};

// The live units and the in-view words against brute force: after removals in random batches, a
// pose's words hold exactly the live units in its view, in ascending words, and their points (the
// cover's bound) are those units' points.
TEST(LiveUnitBits, InViewWordsHoldExactlyTheLiveUnitsInView) {
  const OccludedWorld world;
  const SurfaceUnits& units = world.units;
  const VisibilityModel visibility(world.points, units, world.occlusion, world.camera);
  LiveUnitBits live(units);
  ASSERT_GE(live.planes(), 2);  // the world's units hold up to a few points: weights need planes
  std::vector<char> removed(units.size(), 0);
  std::mt19937_64 rng(5);
  std::uint64_t in_view_points = 0;
  for (int round = 0; round < 6; ++round) {
    for (std::size_t k = 0; k < world.poses.size(); k += 7) {
      const Pose& pose = world.poses[k];
      const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
      UnitSet expected;
      std::uint64_t expected_points = 0;
      for (std::uint32_t u = 0; u < units.size(); ++u)
        if (!removed[u] && world.camera.in_frustum(f, pose.position, world.points[units.rep(u)])) {
          expected.push_back(u);
          expected_points += units.weight(u);
        }
      std::vector<ViewWord> words;
      visibility.in_view_words(pose, live, words);
      UnitSet got;
      for (std::size_t w = 0; w < words.size(); ++w) {
        ASSERT_NE(words[w].todo, 0u);
        ASSERT_EQ(words[w].seen, 0u);
        if (w > 0) {
          ASSERT_LT(words[w - 1].word, words[w].word);
        }
        for_each_unit(words[w].word, words[w].todo, [&](std::uint32_t u) { got.push_back(u); });
      }
      ASSERT_EQ(got, expected) << "round " << round << " pose " << k;
      ASSERT_EQ(live.points(words.data(), words.data() + words.size(), true), expected_points);
      ASSERT_EQ(live.points(words.data(), words.data() + words.size(), false), 0u);
      // Half of them as seen: the points of those still live.
      std::uint64_t half = 0;
      for (ViewWord& v : words) {
        v.seen = v.todo & 0x5555555555555555ull;
        for_each_unit(v.word, v.seen, [&](std::uint32_t u) { half += units.weight(u); });
      }
      ASSERT_EQ(live.points(words.data(), words.data() + words.size(), false), half);
      in_view_points += expected_points;
    }
    for (std::uint32_t u = 0; u < units.size(); ++u)
      if (!removed[u] && rng() % 4 == 0) {
        removed[u] = 1;
        live.remove(u);
      }
    ASSERT_EQ(live.removed(), removed);
  }
  EXPECT_GT(in_view_points, 10000u);
}

// The lazy cover must pick exactly what the plain greedy picks.
TEST(LazyCover, EachPickHasTheLargestExactGainOfItsTurn) {
  const OccludedWorld world;
  const SurfaceUnits& units = world.units;
  const std::vector<Pose>& poses = world.poses;
  const VisibilityModel visibility(world.points, units, world.occlusion, world.camera);
  const std::vector<UnitSet> seen = visibility.visible_units(poses);
  const std::uint64_t min_gain = 3;

  for (int batch : {1, 16}) {
    LazyCover cover(visibility, 0.0, batch);
    // In two pools, the second added after some picks (as the densifying rounds do).
    const std::vector<Pose> first(poses.begin(), poses.begin() + 150), second(poses.begin() + 150, poses.end());
    cover.add(first, std::vector<int>(first.size(), 0));
    cover.run(min_gain, units.point_count() / 3);
    const std::size_t early = cover.picks().size();
    ASSERT_GT(early, 0u);
    cover.add(second, std::vector<int>(second.size(), 0));
    cover.run(min_gain);
    ASSERT_GE(cover.picks().size(), early + 5) << "batch " << batch;
    // Each pick has the largest exact gain of the pool at its turn (ties may go either way).
    std::vector<char> covered(units.size(), 0);
    std::uint64_t points = 0;
    for (std::size_t k = 0; k < cover.picks().size(); ++k) {
      const std::vector<std::uint64_t> g = exact_gains(seen, k < early ? 150 : poses.size(), units, covered);
      const int pick = cover.picks()[k];
      ASSERT_EQ(g[pick], *std::max_element(g.begin(), g.end())) << "batch " << batch << " pick " << k;
      ASSERT_GE(g[pick], min_gain);
      ASSERT_EQ(cover.gains()[k], g[pick]);
      for (std::uint32_t u : seen[pick])
        if (!covered[u]) covered[u] = 1, points += units.weight(u);
    }
    // It stopped because nothing left adds min_gain points.
    const std::vector<std::uint64_t> g = exact_gains(seen, poses.size(), units, covered);
    EXPECT_LT(*std::max_element(g.begin(), g.end()), min_gain) << "batch " << batch;
    EXPECT_EQ(cover.covered_points(), points);
    // Evaluations did stop early, and the picks above are still the greedy's: a stopped
    // evaluation keeps an upper bound as its key (lowering that key, or leaving the walks still
    // to do out of it, fails them). The same cover with every evaluation walked in full makes
    // more walks (its picks may break ties otherwise: which candidates are evaluated differs).
    EXPECT_GT(cover.early_stops(), 10) << "batch " << batch;
    LazyCover full(visibility, 0.0, batch, false);
    full.add(first, std::vector<int>(first.size(), 0));
    full.run(min_gain, units.point_count() / 3);
    full.add(second, std::vector<int>(second.size(), 0));
    full.run(min_gain);
    EXPECT_EQ(full.early_stops(), 0);
    EXPECT_EQ(full.covered_points(), cover.covered_points()) << "batch " << batch;
    EXPECT_LT(cover.walks(), full.walks() * 3 / 4) << "batch " << batch;
  }
}

// The cap on evaluations per pick: a pick follows at most cap + batch new evaluations (the cap is
// checked between rounds of evaluations; cap + batch - 1 unless the round that reaches it finds no
// gain), each pick's gain is still its exact gain at its turn, and a cap that is never reached
// changes nothing.
TEST(LazyCover, CapOnEvaluationsPerPickBoundsTheSearchOfEachPick) {
  const OccludedWorld world;
  const SurfaceUnits& units = world.units;
  const VisibilityModel visibility(world.points, units, world.occlusion, world.camera);
  const std::vector<UnitSet> seen = visibility.visible_units(world.poses);
  const std::vector<int> subspaces(world.poses.size(), 0);
  const std::uint64_t stop = units.point_count() * 9 / 10;
  for (int batch : {1, 4}) {
    LazyCover free(visibility, 0.0, batch);
    free.add(world.poses, subspaces);
    free.run(1, stop);
    const int cap = 3;
    // Without a cap the greedy needs more than the cap allows: the check below can fail.
    ASSERT_GT(free.evaluations(), static_cast<int>(free.picks().size()) * (cap + batch)) << "batch " << batch;
    EXPECT_EQ(free.capped_picks(), 0);

    LazyCover capped(visibility, 0.0, batch);
    capped.set_max_evaluations_per_pick(cap);
    capped.add(world.poses, subspaces);
    capped.run(1, stop);
    ASSERT_GE(capped.covered_points(), stop);
    EXPECT_GT(capped.capped_picks(), 0) << "batch " << batch;
    EXPECT_LE(capped.evaluations(), static_cast<int>(capped.picks().size()) * (cap + batch)) << "batch " << batch;
    std::vector<char> covered(units.size(), 0);
    for (std::size_t k = 0; k < capped.picks().size(); ++k) {
      const std::vector<std::uint64_t> g = exact_gains(seen, world.poses.size(), units, covered);
      const int pick = capped.picks()[k];
      ASSERT_EQ(capped.gains()[k], g[pick]) << "batch " << batch << " pick " << k;
      ASSERT_GT(g[pick], 0u);
      for (std::uint32_t u : seen[pick]) covered[u] = 1;
    }

    // A capped pick below min_gain does not end the cover: it ends only when nothing left adds
    // min_gain points, as without the cap.
    const std::uint64_t min_gain = 20;
    LazyCover tail(visibility, 0.0, batch);
    tail.set_max_evaluations_per_pick(1);
    tail.add(world.poses, subspaces);
    tail.run(min_gain);
    const std::vector<std::uint64_t> left = exact_gains(seen, world.poses.size(), units, tail.covered());
    EXPECT_LT(*std::max_element(left.begin(), left.end()), min_gain) << "batch " << batch;

    LazyCover loose(visibility, 0.0, batch);
    loose.set_max_evaluations_per_pick(1 << 30);
    loose.add(world.poses, subspaces);
    loose.run(1, stop);
    EXPECT_EQ(loose.picks(), free.picks()) << "batch " << batch;
    EXPECT_EQ(loose.capped_picks(), 0);
  }
}

}  // namespace
}  // namespace fcplan
