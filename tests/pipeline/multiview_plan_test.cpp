// capture.min_views through the pipeline (a synthetic T-junction): min_views 3 keeps the plan of
// min_views 1 and adds photos, never two within the rate cap's interval, which raise the share of
// the cloud covered by three photos 10 deg apart; the viewpoint repair adds viewpoints that the
// new path visits.
#include <gtest/gtest.h>

#include "fcplan/eval/photo_views.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

struct PlannedRun {
  ScenePlan s;
  double covered = 0.0;  // percent: 3 photos, two 10 deg apart
};

PlannedRun plan(const scenes::SyntheticScene& scene, int min_views, bool repair) {
  PlannerConfig config = test::demo_config(scene);
  config.seed = 3;
  config.trajectory.max_iterations = 30;
  config.capture.min_views = min_views;
  config.capture.advanced.repair_viewpoints = repair;
  SurfaceCloud cloud;
  cloud.points = scene.points;
  SceneOptions options;
  options.evaluate = false;
  PlannedRun r{plan_scene(cloud, config, options)};
  PlannerConfig k3 = r.s.local_config;
  k3.capture.min_views = 3;
  r.covered = eval::capture_metrics(scene.points, photo_poses(r.s.plan), EvalStageConfig(k3)).covered;
  return r;
}

TEST(MultiViewPlan, MinViewsThreeKeepsThePlanAndAddsPhotos) {
  const scenes::SyntheticScene scene = scenes::t_junction();
  const PlannedRun one = plan(scene, 1, false), three = plan(scene, 3, false);
  ASSERT_EQ(one.s.plan.viewpoints.viewpoints.size(), three.s.plan.viewpoints.viewpoints.size());
  for (std::size_t i = 0; i < one.s.plan.viewpoints.viewpoints.size(); ++i)
    EXPECT_EQ(one.s.plan.viewpoints.viewpoints[i].pose.position, three.s.plan.viewpoints.viewpoints[i].pose.position);
  EXPECT_EQ(one.s.plan.trajectory->samples.size(), three.s.plan.trajectory->samples.size());
  const PhotoSchedule& p = *three.s.plan.photos;
  EXPECT_EQ(one.s.plan.photos->for_views, 0);
  EXPECT_GT(p.for_views, 0);
  EXPECT_EQ(p.photos.size(), one.s.plan.photos->photos.size() + static_cast<std::size_t>(p.for_views));
  const double gap = three.s.local_config.capture.advanced.min_photo_interval_s;
  for (std::size_t k = 1; k < p.photos.size(); ++k)
    if (p.photos[k].viewpoint < 0 || p.photos[k - 1].viewpoint < 0) {
      EXPECT_GE(p.photos[k].t_s - p.photos[k - 1].t_s, gap - 1e-9) << k;
    }
  EXPECT_GT(three.covered, one.covered);
}

TEST(MultiViewPlan, TheRepairAddsViewpointsThePathVisits) {
  const scenes::SyntheticScene scene = scenes::t_junction();
  const PlannedRun three = plan(scene, 3, false), repaired = plan(scene, 3, true);
  const auto& steps = repaired.s.plan.viewpoints.steps;
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.back().name, "multi-view repair (capture.min_views)");
  const std::size_t added = static_cast<std::size_t>(steps.back().viewpoints);
  EXPECT_EQ(repaired.s.plan.viewpoints.viewpoints.size(), three.s.plan.viewpoints.viewpoints.size() + added);
  std::vector<char> visited(repaired.s.plan.viewpoints.viewpoints.size(), 0);
  for (const Waypoint& w : repaired.s.plan.path().waypoints)
    if (w.viewpoint >= 0) visited[static_cast<std::size_t>(w.viewpoint)] = 1;
  for (char v : visited) EXPECT_TRUE(v);
  EXPECT_GT(added, 0u);
  EXPECT_GT(repaired.covered, three.covered);
}

}  // namespace
}  // namespace fcplan
