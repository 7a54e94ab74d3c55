// The scale-dependent defaults of a plan without a preset (src/pipeline/scene_defaults.cpp): the
// ground, which a structure stands on unless the user says otherwise, and the frame of the lines
// that say what was derived.
#include <gtest/gtest.h>

#include <algorithm>

#include "fcplan/pipeline/scene_defaults.hpp"

namespace fcplan {
namespace {

bool any_line_has(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

TEST(SceneDefaults, TheGroundIsTheLowestPointUnlessTheUserSaysOtherwise) {
  const Aabb bounds{Vec3(-5, -3, 2), Vec3(5, 3, 10)};
  {
    PlannerConfig c;  // neither key: a ground at the lowest point
    const auto lines = fit_defaults_to_scene(c, {}, bounds, 0.1);
    EXPECT_TRUE(c.scene.has_ground);
    EXPECT_DOUBLE_EQ(c.scene.ground_z_m, 2.0);
    EXPECT_TRUE(any_line_has(lines, "scene.has_ground = true, scene.ground_z_m = 2.000"));
    EXPECT_DOUBLE_EQ(c.scene.start_m.z(), 2.0 + c.scene.ground_safe_height_m);  // the start above it
  }
  {
    PlannerConfig c;  // has_ground: false kept
    c.scene.has_ground = false;
    fit_defaults_to_scene(c, {"scene.has_ground"}, bounds, 0.1);
    EXPECT_FALSE(c.scene.has_ground);
  }
  {
    PlannerConfig c;  // has_ground alone: the height derived
    c.scene.has_ground = true;
    fit_defaults_to_scene(c, {"scene.has_ground"}, bounds, 0.1);
    EXPECT_DOUBLE_EQ(c.scene.ground_z_m, 2.0);
  }
  {
    PlannerConfig c;  // ground_z_m alone: a ground there
    c.scene.ground_z_m = -1.0;
    const auto lines = fit_defaults_to_scene(c, {"scene.ground_z_m"}, bounds, 0.1);
    EXPECT_TRUE(c.scene.has_ground);
    EXPECT_DOUBLE_EQ(c.scene.ground_z_m, -1.0);
    EXPECT_TRUE(any_line_has(lines, "scene.has_ground = true (scene.ground_z_m is set)"));
  }
  {
    PlannerConfig c;  // the lines are in the user's frame: local + offset
    const auto lines = fit_defaults_to_scene(c, {}, bounds, 0.1, Vec3(500000, 5000000, 300));
    EXPECT_DOUBLE_EQ(c.scene.ground_z_m, 2.0);  // the config stays in the planner's frame
    EXPECT_TRUE(any_line_has(lines, "scene.ground_z_m = 302.000")) << lines.front();
    EXPECT_TRUE(any_line_has(lines, "scene.start_m = [500000.000, "));
  }
}

}  // namespace
}  // namespace fcplan
