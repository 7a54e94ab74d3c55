// A plan short of its coverage target says so, with the unseen surface's reasons and the fixes
// in the order of those reasons' shares; a plan that reaches its target says nothing.
#include <gtest/gtest.h>

#include <functional>
#include <numeric>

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
  EXPECT_FALSE(coverage_shortfall(98.5, vr, nullptr, config));
  EXPECT_FALSE(coverage_shortfall(99.7, vr, nullptr, config));
  EXPECT_TRUE(coverage_shortfall(97.9, vr, nullptr, config));
}

UnseenReasons reasons(std::initializer_list<std::pair<UnseenCause, std::size_t>> counts) {
  UnseenReasons r;
  for (const auto& [c, n] : counts) r.count[static_cast<int>(c)] = n;
  return r;
}

// The evaluation's reasons give the shares, largest first, and each reason its own fixes.
TEST(CoverageShortfall, SharesAndFixesFollowThePointsReasons) {
  PlannerConfig config;
  config.scene.has_ground = true;
  config.scene.ground_z_m = 2.0;
  config.scene.map_resolution_m = 0.4;
  config.viewpoints.distance_m = 8.0;
  config.viewpoints.min_clearance_m = 3.0;
  const UnseenReasons r = reasons({{UnseenCause::kEnclosed, 50}, {UnseenCause::kNotChosen, 30},
                                   {UnseenCause::kClearance, 15}, {UnseenCause::kGimbal, 5}});
  const auto s = coverage_shortfall(70.7, ViewpointResult{}, &r, config, 40.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->basis, "points");
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kEnclosed), 0.5);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kNotChosen), 0.3);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kClearance), 0.15);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kGimbal), 0.05);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kAirspace), 0.0);
  ASSERT_EQ(s->fixes.size(), 4u);
  EXPECT_TRUE(has(s->fixes[0], "scene.has_ground: false (now true, ground at z = 2 m)")) << s->fixes[0];
  EXPECT_TRUE(has(s->fixes[1], "a finer scene.map_resolution_m (now 0.4 m)")) << s->fixes[1];
  EXPECT_TRUE(has(s->fixes[2], "viewpoints.min_clearance_m (now 3 m)")) << s->fixes[2];
  EXPECT_TRUE(has(s->fixes[3], "camera.pitch_min_deg .. pitch_max_deg (now -85 .. 70)")) << s->fixes[3];
  const std::string t = s->text();
  for (const char* part : {"viewpoint coverage 70.7 %", "target 99.5 %", "of the points no viewpoint sees",
                           "50.0 % faces enclosed space", "(enclosed); 30.0 % is seen by safe poses the cover did not choose",
                           "15.0 % is seen only from closer than the clearance allows (clearance)", "5.0 % is seen only beyond"})
    EXPECT_TRUE(has(t, part)) << part << " in: " << t;
  EXPECT_FALSE(has(t, "airspace")) << t;

  // Without a ground, enclosed surface has no fix; a structure a few clearances across may not be in metres.
  config.scene.has_ground = false;
  const auto tiny = coverage_shortfall(70.7, ViewpointResult{}, &r, config, 5.0);
  ASSERT_TRUE(tiny);
  ASSERT_EQ(tiny->fixes.size(), 4u);
  EXPECT_TRUE(has(tiny->fixes[0], "map_resolution_m"));
  EXPECT_TRUE(has(tiny->fixes[1], "min_clearance_m"));
  EXPECT_TRUE(has(tiny->fixes[2], "--scale if the cloud is not in metres (it spans 5 m")) << tiny->fixes[2];
  EXPECT_TRUE(has(tiny->fixes[3], "pitch_min_deg"));
}

// Without an evaluation, the viewpoint stage's units stand in, and the warning says so.
TEST(CoverageShortfall, WithoutAnEvaluationTheStagesUnitsStandIn) {
  ViewpointResult vr;
  vr.unseen_internal = 10, vr.unseen_gimbal = 30, vr.unseen_occluded = 60;
  PlannerConfig config;
  config.viewpoints.min_clearance_m = 3.0;
  const auto s = coverage_shortfall(70.7, vr, nullptr, config);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->basis, "units");
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kClearance), 0.1);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kGimbal), 0.3);
  EXPECT_DOUBLE_EQ(s->of(UnseenCause::kOccludedEverywhere), 0.6);
  ASSERT_EQ(s->fixes.size(), 3u);
  EXPECT_TRUE(has(s->fixes[0], "camera.max_range_m (now 11 m)")) << s->fixes[0];
  EXPECT_TRUE(has(s->fixes[1], "pitch_min_deg"));
  EXPECT_TRUE(has(s->fixes[2], "min_clearance_m (now 3 m)"));
  EXPECT_TRUE(has(s->text(), "of the surface no viewpoint sees, 60.0 % is hidden from every pose")) << s->text();
}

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
  EXPECT_EQ(buried.shortfall->basis, "points");
  EXPECT_NEAR(std::accumulate(buried.shortfall->share.begin(), buried.shortfall->share.end(), 0.0), 1.0, 1e-12);
  EXPECT_TRUE(has(buried.shortfall->text(), "below its target 99.5 %")) << buried.shortfall->text();
  EXPECT_TRUE(has(buried.shortfall->fixes.front(), "scene.has_ground: false")) << buried.shortfall->text();
}

// A truss of thin members is covered to its target; nothing to warn about.
TEST(CoverageShortfall, TheLatticeTowerReachesItsTarget) {
  const ScenePlan plan = plan_demo_scene(scenes::lattice_tower());
  EXPECT_FALSE(plan.shortfall) << plan.shortfall->text();
}

// The canopy on a 0.4 m map (the derivation's before it followed the point spacing) misses its
// target, and the warning points at the map; at the derived 0.25 m it reaches it and says nothing.
TEST(CoverageShortfall, TheCanopyWarnsOnACoarseMapAndTheDerivedOneFixesIt) {
  const ScenePlan coarse = plan_demo_scene(scenes::canopy(), [](PlannerConfig& c) { c.scene.map_resolution_m = 0.4; });
  ASSERT_TRUE(coarse.shortfall) << *coarse.metrics->viewpoint_coverage;
  EXPECT_GT(coarse.shortfall->of(UnseenCause::kNotChosen), 0.5) << coarse.shortfall->text();
  EXPECT_TRUE(has(coarse.shortfall->fixes.front(), "a finer scene.map_resolution_m (now 0.4 m)")) << coarse.shortfall->text();
  const ScenePlan derived = plan_demo_scene(scenes::canopy());
  ASSERT_TRUE(derived.metrics && derived.metrics->viewpoint_coverage);
  EXPECT_GT(*derived.metrics->viewpoint_coverage, 98.5);
  EXPECT_FALSE(derived.shortfall) << derived.shortfall->text();
}

}  // namespace
}  // namespace fcplan
