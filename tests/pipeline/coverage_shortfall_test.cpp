// A plan short of its coverage target says so, with the unseen surface's reasons and the fixes
// in the order of those reasons' shares; a plan that reaches its target says nothing.
#include <gtest/gtest.h>

#include <functional>

#include "fcplan/pipeline/coverage_shortfall.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CoverageShortfall, WithinAPointOfTheTargetIsNotReported) {
  ViewpointResult vr;
  vr.unseen_occluded = 10;
  PlannerConfig config;
  config.viewpoints.coverage_target = 0.99;
  EXPECT_FALSE(coverage_shortfall(98.5, vr, config));
  EXPECT_FALSE(coverage_shortfall(99.7, vr, config));
  EXPECT_TRUE(coverage_shortfall(97.9, vr, config));
}

TEST(CoverageShortfall, SharesAndFixesFollowTheReasons) {
  ViewpointResult vr;
  vr.unseen_internal = 10, vr.unseen_gimbal = 30, vr.unseen_occluded = 60;
  PlannerConfig config;
  config.scene.has_ground = true;
  config.scene.ground_z_m = 2.0;
  config.viewpoints.distance_m = 8.0;
  config.viewpoints.min_clearance_m = 3.0;
  const auto s = coverage_shortfall(70.7, vr, config);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->internal_share, 0.1);
  EXPECT_DOUBLE_EQ(s->gimbal_share, 0.3);
  EXPECT_DOUBLE_EQ(s->occluded_share, 0.6);
  ASSERT_EQ(s->fixes.size(), 4u);
  EXPECT_TRUE(has(s->fixes[0], "viewpoints.distance_m (now 8 m)")) << s->fixes[0];
  EXPECT_TRUE(has(s->fixes[1], "camera.pitch_min_deg .. pitch_max_deg (now -85 .. 70)")) << s->fixes[1];
  EXPECT_TRUE(has(s->fixes[2], "scene.has_ground: false")) << s->fixes[2];
  EXPECT_TRUE(has(s->fixes[3], "viewpoints.min_clearance_m (now 3 m)")) << s->fixes[3];
  const std::string t = s->text();
  for (const char* part : {"viewpoint coverage 70.7 %", "target 99.5 %", "10.0 % has no safe pose", "30.0 % only beyond",
                           "60.0 % is occluded"})
    EXPECT_TRUE(has(t, part)) << part << " in: " << t;
  // Without a ground, the ground is not offered as a fix; a reason with no units offers nothing.
  config.scene.has_ground = false;
  vr.unseen_gimbal = 0;
  const auto t2 = coverage_shortfall(70.7, vr, config);
  ASSERT_TRUE(t2);
  ASSERT_EQ(t2->fixes.size(), 2u);
  EXPECT_TRUE(has(t2->fixes[0], "distance_m"));
  EXPECT_TRUE(has(t2->fixes[1], "min_clearance_m"));
}

// A synthetic scene planned as `fcplan demo` plans it (its start and ground), without a trajectory;
// `adjust` changes the config first.
ScenePlan plan_demo_scene(const scenes::SyntheticScene& scene, const std::function<void(PlannerConfig&)>& adjust = {}) {
  SurfaceCloud cloud;
  cloud.points = scene.points;
  PlannerConfig config = test::demo_config(scene);
  if (adjust) adjust(config);
  SceneOptions options;
  options.trajectory = false;
  return plan_scene(cloud, config, options);
}

// The demo's tower reaches its target (as `fcplan demo` plans it) and says nothing; with the
// ground raised to its top, it is all under the ground, where no viewpoint may be, and the plan
// says so.
TEST(CoverageShortfall, APlanUnderItsTargetReportsIt) {
  const scenes::SyntheticScene scene = scenes::tower();
  const ScenePlan fine = plan_demo_scene(scene);
  ASSERT_TRUE(fine.metrics && fine.metrics->viewpoint_coverage);
  EXPECT_GT(*fine.metrics->viewpoint_coverage, 98.5);
  EXPECT_FALSE(fine.shortfall) << fine.shortfall->text();

  const Aabb box = bounds_of(scene.points);
  const ScenePlan buried = plan_demo_scene(scene, [&](PlannerConfig& config) {
    config.scene.has_ground = true;
    config.scene.ground_z_m = box.max.z() - 1.0;
    config.scene.start_m = Vec3(scene.start_m.x(), scene.start_m.y(), box.max.z() + 2.0);
  });
  ASSERT_TRUE(buried.shortfall) << *buried.metrics->viewpoint_coverage;
  EXPECT_LT(buried.shortfall->coverage_pct, 98.5);
  EXPECT_NEAR(buried.shortfall->internal_share + buried.shortfall->gimbal_share + buried.shortfall->occluded_share +
                  buried.shortfall->airspace_share,
              1.0, 1e-12);
  EXPECT_TRUE(has(buried.shortfall->text(), "below its target 99.5 %")) << buried.shortfall->text();
  EXPECT_TRUE(has(buried.shortfall->fixes.front(), "scene.has_ground: false")) << buried.shortfall->text();
}

// A truss of thin members is covered to its target; nothing to warn about.
TEST(CoverageShortfall, TheLatticeTowerReachesItsTarget) {
  const ScenePlan plan = plan_demo_scene(scenes::lattice_tower());
  EXPECT_FALSE(plan.shortfall) << plan.shortfall->text();
}

}  // namespace
}  // namespace fcplan
