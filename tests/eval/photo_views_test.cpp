// What a set of photos gives each point (eval::photo_views / capture_metrics), on arrangements whose
// answers are known: how many photos see a point, the triangulation-angle rule, the GSD.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "fcplan/core/angles.hpp"
#include "fcplan/core/camera.hpp"
#include "fcplan/eval/photo_views.hpp"

namespace fcplan::eval {
namespace {

TimedPose shot(double t, const Vec3& eye, const Vec3& target) {
  TimedPose p;
  p.t_s = t;
  p.pose.position = eye;
  look_at(eye, target, p.pose.pitch_rad, p.pose.yaw_rad);
  return p;
}

// A camera at `distance` from `target`, at `angle_deg` about the z axis from the -x direction.
Vec3 around(const Vec3& target, double distance, double angle_deg) {
  const double a = deg2rad(angle_deg);
  return target + distance * Vec3(-std::cos(a), std::sin(a), 0.0);
}

EvalStageConfig eval_config(int min_views, double min_angle_deg) {
  PlannerConfig c = test::paper_config();
  c.capture.min_views = min_views;
  c.capture.min_triangulation_deg = min_angle_deg;
  return EvalStageConfig(c);
}

TEST(PhotoViews, APointSeenByExactlyThreePhotosCountsThree) {
  // Two points 20 m apart; three photos look at the first from 5 m, one at the second, and one
  // looks away from both.
  const Vec3 a(0, 0, 0), b(0, 20, 0);
  const std::vector<Vec3> cloud{a, b};
  const std::vector<TimedPose> photos{shot(0, around(a, 5, -30), a), shot(1, around(a, 5, 0), a),
                                      shot(2, around(a, 5, 30), a), shot(3, around(b, 5, 0), b),
                                      shot(4, Vec3(0, 10, 0), Vec3(0, 10, 10))};
  PhotoViews views;
  const CaptureMetrics m = capture_metrics(cloud, photos, eval_config(3, 10), &views);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views.count[0], 3);
  EXPECT_EQ(views.count[1], 1);
  EXPECT_NEAR(views.spread_deg[0], 60.0, 0.01);  // the outer two photos' directions
  EXPECT_EQ(views.spread_deg[1], 0.0f);
  EXPECT_EQ(m.photos, 5u);
  EXPECT_DOUBLE_EQ(m.seen_1, 100.0);
  EXPECT_DOUBLE_EQ(m.seen_2, 50.0);
  EXPECT_DOUBLE_EQ(m.seen_3, 50.0);
  EXPECT_DOUBLE_EQ(m.covered, 50.0);
  EXPECT_DOUBLE_EQ(m.max_photos_per_s, 1.0);
  // Behind a wall a photo does not count: a wall between the fourth camera and b hides it.
  std::vector<Vec3> walled = cloud;
  const Vec3 eye = around(b, 5, 0);
  for (double y = -1; y <= 1.001; y += 0.1)
    for (double z = -1; z <= 1.001; z += 0.1) walled.push_back(Vec3(eye.x() + 2.5, b.y() + y, z));
  capture_metrics(walled, photos, eval_config(3, 10), &views);
  EXPECT_EQ(views.count[0], 3);
  EXPECT_EQ(views.count[1], 0);
}

TEST(PhotoViews, TwoPhotosTriangulateOnlyWhenTheirDirectionsDifferByTheAngle) {
  const Vec3 p(0, 0, 0);
  const std::vector<Vec3> cloud{p};
  for (const double apart : {8.0, 12.0}) {
    const std::vector<TimedPose> pair{shot(0, around(p, 6, 0), p), shot(1, around(p, 6, apart), p)};
    PhotoViews views;
    capture_metrics(cloud, pair, eval_config(2, 10), &views);
    ASSERT_EQ(views.count[0], 2);
    EXPECT_NEAR(views.spread_deg[0], apart, 1e-3);
    EXPECT_EQ(views.covered(0, 2, 10.0), apart >= 10.0) << apart;
    EXPECT_TRUE(views.covered(0, 2, 0.0));   // the rule off
    EXPECT_TRUE(views.covered(0, 1, 10.0));  // one view needs no angle
    EXPECT_FALSE(views.covered(0, 3, 0.0));
  }
}

TEST(PhotoViews, APlaneFacingADatasheetCameraGetsItsGsd) {
  // A 4 x 3 m plane at x = D, a camera at the origin looking along +x: every point's depth is D.
  PlannerConfig c = test::paper_config();
  c.camera.sensor_width_mm = 13.2, c.camera.sensor_height_mm = 8.8, c.camera.focal_length_mm = 8.8;
  c.camera.image_width_px = 5472, c.camera.image_height_px = 3648;
  c.capture.gsd_mm_per_px = 2.0;
  const double d = 6.0, expected = d * 1000.0 * (13.2 / 5472) / 8.8;  // 1.645 mm/px
  std::vector<Vec3> plane;
  for (double y = -2; y <= 2.001; y += 0.1)
    for (double z = -1.5; z <= 1.5001; z += 0.1) plane.emplace_back(d, y, z);
  const CaptureMetrics m = capture_metrics(plane, {shot(0, Vec3::Zero(), Vec3(d, 0, 0))}, EvalStageConfig(c));
  ASSERT_TRUE(m.gsd.has_value());
  EXPECT_NEAR(m.gsd->median, expected, 0.01 * expected);
  EXPECT_NEAR(m.gsd->max, expected, 0.01 * expected);
  EXPECT_DOUBLE_EQ(*m.gsd->worse_than_target, 0.0);
  ASSERT_TRUE(m.median_incidence_deg.has_value());
  EXPECT_LT(*m.median_incidence_deg, 20.0);  // the plane faces the camera
  // Without a datasheet: no GSD figures.
  const CaptureMetrics angles_only = capture_metrics(plane, {shot(0, Vec3::Zero(), Vec3(d, 0, 0))},
                                                     EvalStageConfig(test::paper_config()));
  EXPECT_FALSE(angles_only.gsd.has_value());
}

}  // namespace
}  // namespace fcplan::eval
