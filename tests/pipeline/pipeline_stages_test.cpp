// run_pipeline reports each stage as it ends, in order, with that stage's result filled in and
// the later ones not yet: the command line prints progress from it.
#include <gtest/gtest.h>

#include <vector>

#include "fcplan/pipeline/planner.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace fcplan {
namespace {

TEST(PipelineStages, EachStageIsReportedOnceInOrderWithItsResult) {
  const scenes::SyntheticScene scene = scenes::cylinder();
  SurfaceCloud cloud;
  cloud.points = scene.points;
  PlannerConfig config;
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
          EXPECT_EQ(p.path(), nullptr);
          break;
        case PipelineStage::kPlanning:
          ASSERT_NE(p.path(), nullptr);
          EXPECT_GT(p.path()->length_m, 0.0);
          EXPECT_FALSE(p.trajectory.has_value());
          break;
        case PipelineStage::kTrajectory:
          ASSERT_TRUE(p.trajectory.has_value());
          EXPECT_GT(p.trajectory->execution_time_s, 0.0);
          break;
      }
    };
    const Plan plan = run_pipeline(cloud, config, options);
    std::vector<PipelineStage> expected{PipelineStage::kDecomposition, PipelineStage::kViewpoints,
                                        PipelineStage::kPlanning};
    if (trajectory) expected.push_back(PipelineStage::kTrajectory);
    EXPECT_EQ(seen, expected) << "trajectory " << trajectory;
    EXPECT_EQ(plan.trajectory.has_value(), trajectory);
  }
}

}  // namespace
}  // namespace fcplan
