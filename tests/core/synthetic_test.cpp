#include <gtest/gtest.h>

#include "fcplan/core/error.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace fcplan {
namespace {

TEST(Synthetic, CylinderPointsLieOnTheSurface) {
  const auto s = scenes::cylinder();
  ASSERT_GT(s.points.size(), 1000u);
  for (const Vec3& p : s.points) {
    const double r = std::hypot(p.x(), p.y());
    const bool side = std::abs(r - 1.5) < 1e-9;
    const bool cap = (std::abs(p.z()) < 1e-9 || std::abs(p.z() - 16.0) < 1e-9) && r <= 1.5 + 1e-9;
    EXPECT_TRUE(side || cap) << p.transpose();
  }
}

TEST(Synthetic, EverySceneIsDeterministicAndNonEmpty) {
  for (const auto& name : scenes::scene_names()) {
    const auto a = scenes::make_scene(name), b = scenes::make_scene(name);
    ASSERT_GT(a.points.size(), 500u) << name;
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
    EXPECT_GE(a.expected_branches, 0);
  }
  for (const char* name : {"cylinder", "t_junction", "cross", "l_bend", "box_building", "tower"}) {
    EXPECT_GT(scenes::make_scene(name).expected_branches, 0) << name;
  }
  EXPECT_THROW(scenes::make_scene("teapot"), InputError);
}

TEST(Synthetic, UnionDropsInteriorPoints) {
  const auto s = scenes::cross();
  for (const Vec3& p : s.points) {
    // No point strictly inside either tube.
    EXPECT_FALSE(std::hypot(p.y(), p.z()) < 1.5 - 1e-6 && std::abs(p.x()) < 16.0 - 1e-6 &&
                 std::hypot(p.x(), p.z()) < 1.5 - 1e-6);
  }
}

}  // namespace
}  // namespace fcplan
