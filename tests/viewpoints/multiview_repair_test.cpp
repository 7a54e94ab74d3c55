// Viewpoints for multi-view coverage (viewpoints/multiview_repair.hpp): a wall photographed three
// times from one spot has every point it shows seen three times from one direction, so none
// triangulates (capture.min_triangulation_deg 10); the repair's viewpoints bring them to the rule,
// checked with the metric's own counting (eval::photo_views).
#include "fcplan/viewpoints/multiview_repair.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"
#include "fcplan/eval/photo_views.hpp"
#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {
namespace {

TEST(MultiViewRepair, ViewpointsTriangulateAWallSeenFromOneSpot) {
  SurfaceCloud cloud;
  for (double y = -6; y <= 6.001; y += 0.1)
    for (double z = 0; z <= 10.001; z += 0.1) cloud.points.emplace_back(0.0, y, z);
  PlannerConfig c = test::paper_config();
  c.viewpoints.distance_m = 6.0;
  c.viewpoints.min_clearance_m = 2.0;
  c.capture.min_views = 3;
  const ViewpointStageConfig config(c);
  ViewpointResult vr;
  vr.map = build_volumetric_map(cloud.points, config);
  vr.viewpoints.push_back({{Vec3(-6.0, 0.0, 5.0), 0.0, 0.0}, 0, 0});
  const Pose spot{Vec3(-6.0, 0.0, 5.0), 0.0, 0.0};
  const std::vector<Pose> photos{spot, spot, spot};
  const MultiViewRule rule{3, 10.0};
  const MultiViewRepair repair = repair_multiview(cloud, vr, photos, config, rule);
  ASSERT_FALSE(repair.added.empty());
  EXPECT_GT(repair.short_points, 0u);
  EXPECT_GT(repair.repaired_points, 0u);

  std::vector<TimedPose> all;
  for (const Pose& p : photos) all.push_back({0.0, p});
  EvalStageConfig eval(c);
  eval::PhotoViews before, after;
  eval::capture_metrics(cloud.points, all, eval, &before);
  for (const Viewpoint& v : repair.added) {
    // Clear of the wall (either side: a wall without thickness shows its points to both).
    double nearest = 1e9;
    for (const Vec3& p : cloud.points) nearest = std::min(nearest, (p - v.pose.position).norm());
    EXPECT_GE(nearest, 2.0 - 1e-9);
    all.push_back({0.0, v.pose});
  }
  eval::capture_metrics(cloud.points, all, eval, &after);
  std::size_t shown = 0, covered_before = 0, covered_after = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (before.count[i] == 0) continue;
    ++shown;
    covered_before += before.covered(i, 3, 10.0);
    covered_after += after.covered(i, 3, 10.0);
  }
  EXPECT_GT(shown, 3000u);
  EXPECT_EQ(covered_before, 0u);
  EXPECT_GE(static_cast<double>(covered_after), 0.95 * static_cast<double>(shown));
}

TEST(MultiViewRepair, OneViewNeedsNoRepair) {
  SurfaceCloud cloud;
  for (double y = -3; y <= 3.001; y += 0.1)
    for (double z = 0; z <= 6.001; z += 0.1) cloud.points.emplace_back(0.0, y, z);
  const ViewpointStageConfig config(test::paper_config());
  ViewpointResult vr;
  vr.map = build_volumetric_map(cloud.points, config);
  const MultiViewRepair repair = repair_multiview(cloud, vr, {}, config, MultiViewRule{1, 10.0});
  EXPECT_TRUE(repair.added.empty());
}

}  // namespace
}  // namespace fcplan
