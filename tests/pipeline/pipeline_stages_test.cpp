// run_pipeline reports each stage as it ends, in order, with that stage's result filled in and
// the later ones not yet: the command line prints progress from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "test_support.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace fcplan {
namespace {

TEST(PipelineStages, EachStageIsReportedOnceInOrderWithItsResult) {
  const scenes::SyntheticScene scene = scenes::cylinder();
  SurfaceCloud cloud;
  cloud.points = scene.points;
  PlannerConfig config = test::paper_config();
  config.scene.start_m = scene.start_m;
  config.trajectory.max_iterations = 30;
  for (const bool trajectory : {true, false}) {
    std::vector<PipelineStage> seen;
    PipelineOptions options;
    options.trajectory = trajectory;
    options.on_stage = [&](PipelineStage stage, const Plan& p) {
      seen.push_back(stage);
      switch (stage) {
        case PipelineStage::kDecomposition:
          EXPECT_GT(p.decomposition.decomposition.subspace_count, 0);
          EXPECT_TRUE(p.viewpoints.viewpoints.empty());
          break;
        case PipelineStage::kViewpoints:
          EXPECT_FALSE(p.viewpoints.viewpoints.empty());
          EXPECT_TRUE(p.path().waypoints.empty());
          break;
        case PipelineStage::kPlanning:
          EXPECT_GT(p.path().length_m, 0.0);
          EXPECT_FALSE(p.trajectory.has_value());
          break;
        case PipelineStage::kTrajectory:
          ASSERT_TRUE(p.trajectory.has_value());
          EXPECT_GT(p.trajectory->execution_time_s, 0.0);
          EXPECT_FALSE(p.photos.has_value());
          break;
        case PipelineStage::kPhotos:
          ASSERT_TRUE(p.photos.has_value());
          EXPECT_EQ(p.photos->at_viewpoints, static_cast<int>(p.viewpoints.viewpoints.size()));
          break;
        case PipelineStage::kSorties:
          ADD_FAILURE() << "no sorties without mission.flight_budget_s or mission.drones";
          break;
      }
    };
    const Plan plan = run_pipeline(cloud, config, options);
    std::vector<PipelineStage> expected{PipelineStage::kDecomposition, PipelineStage::kViewpoints,
                                        PipelineStage::kPlanning};
    if (trajectory) expected.insert(expected.end(), {PipelineStage::kTrajectory, PipelineStage::kPhotos});
    EXPECT_EQ(seen, expected) << "trajectory " << trajectory;
    EXPECT_EQ(plan.trajectory.has_value(), trajectory);
  }
}

// plan_scene: the config in the cloud's input frame, the stages in the local one. A cloud shifted
// by an offset (as io's readers recentre a georeferenced one) plans exactly the same in its local
// frame; every value left unset is derived once and reported; the config used is in the input frame.
TEST(PlanScene, PlansInTheLocalFrameWithTheInputFramesConfig) {
  const scenes::SyntheticScene scene = scenes::cylinder();
  SurfaceCloud local;
  local.points = scene.points;
  SurfaceCloud shifted = local;
  shifted.offset_m = Vec3(500000, 4000000, 100);
  PlannerConfig config;
  config.scene.start_m = scene.start_m;
  PlannerConfig shifted_config = config;
  *shifted_config.scene.start_m += shifted.offset_m;
  SceneOptions options;
  options.trajectory = false;
  int setups = 0;
  options.on_setup = [&](const ScenePlan& s) {
    ++setups;
    EXPECT_FALSE(s.derived.empty());
  };
  const ScenePlan a = plan_scene(local, config, options);
  const ScenePlan b = plan_scene(shifted, shifted_config, options);
  EXPECT_EQ(setups, 2);
  ASSERT_EQ(a.plan.viewpoints.viewpoints.size(), b.plan.viewpoints.viewpoints.size());
  for (std::size_t i = 0; i < a.plan.viewpoints.viewpoints.size(); ++i)
    EXPECT_EQ(a.plan.viewpoints.viewpoints[i].pose.position, b.plan.viewpoints.viewpoints[i].pose.position);
  EXPECT_EQ(*b.local_config.scene.start_m, *a.local_config.scene.start_m);
  EXPECT_EQ(*b.config.scene.start_m, *shifted_config.scene.start_m);
  EXPECT_DOUBLE_EQ(*b.config.scene.ground_z_m - *a.config.scene.ground_z_m, 100.0);
  ASSERT_TRUE(a.metrics.has_value());
  EXPECT_GT(*a.metrics->viewpoint_coverage, 90.0);
  // The derived values are those a preset would set: the plan is the same when they are given.
  PlannerConfig given = a.config;
  options.on_setup = nullptr;
  const ScenePlan c = plan_scene(local, given, options);
  EXPECT_TRUE(std::none_of(c.derived.begin(), c.derived.end(), [](const DerivedValue& d) { return d.key != "eval.voxel_m"; }));
  EXPECT_EQ(c.plan.path().length_m, a.plan.path().length_m);
}

// A start in another frame (kilometres away) is refused before any stage runs, in the input frame.
TEST(PlanScene, AFarStartIsRefusedBeforeTheStages) {
  const scenes::SyntheticScene scene = scenes::cylinder();
  SurfaceCloud cloud;
  cloud.points = scene.points;
  PlannerConfig config;
  config.scene.start_m = Vec3(500000, 0, 0);
  bool started = false;
  SceneOptions options;
  options.on_setup = [&](const ScenePlan&) { started = true; };
  try {
    plan_scene(cloud, config, options);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("km from the structure"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(started);
  EXPECT_THROW(plan_scene(SurfaceCloud{}, PlannerConfig{}), PlanningError);
}

// A cloud in centimetres is refused by the library itself (Python and the command line alike),
// before any stage runs.
TEST(PlanScene, ACloudInCentimetresIsRefusedBeforeTheStages) {
  SurfaceCloud cloud;
  cloud.points = scenes::cylinder().points;
  for (Vec3& p : cloud.points) p *= 100.0;
  bool started = false;
  SceneOptions options;
  options.on_setup = [&](const ScenePlan&) { started = true; };
  try {
    plan_scene(cloud, PlannerConfig{}, options);
    FAIL() << "a cloud in centimetres was planned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--scale 0.01"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(started);
}

}  // namespace
}  // namespace fcplan
