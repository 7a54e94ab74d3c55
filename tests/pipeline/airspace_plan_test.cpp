// Every stage honours the airspace (issue 21): no viewpoint, path point or trajectory sample within
// the drone radius of a limit; a ceiling below the structure's top leaves its top face seen only
// from forbidden space, and those points are reported; a start in forbidden space is refused.
#include <gtest/gtest.h>

#include "fcplan/core/error.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

SurfaceCloud cloud_of(const scenes::SyntheticScene& scene) {
  SurfaceCloud c;
  c.points = scene.points;
  return c;
}

PlannerConfig cylinder_config(const scenes::SyntheticScene& scene) {
  PlannerConfig c = test::paper_config();
  c.scene.start_m = scene.start_m;
  c.trajectory.max_iterations = 60;
  return c;
}

// The cylinder (radius 1.5 m, 16 m tall, capped) under a 12 m ceiling, with a keep-out box beside it.
TEST(AirspacePlan, EveryStageKeepsTheLimitsAndTheTopIsSeenOnlyFromAbove) {
  const auto scene = scenes::cylinder();
  PlannerConfig config = cylinder_config(scene);
  config.airspace.ceiling_m = 12.0;
  config.airspace.keep_out_boxes_m = {{-9.0, -2.0, 0.0, -5.0, 2.0, 20.0}};
  const ScenePlan s = plan_scene(cloud_of(scene), config);
  const Airspace& a = s.local_config.airspace;
  const double home_z = s.local_config.scene.start_m->z();
  const double r = config.scene.drone_radius_m;
  ASSERT_FALSE(s.plan.viewpoints.viewpoints.empty());
  for (const Viewpoint& v : s.plan.viewpoints.viewpoints)
    EXPECT_GE(airspace_margin_m(a, v.pose.position, home_z), r) << v.pose.position.transpose();
  const auto& w = s.plan.path().waypoints;
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    for (int k = 0; k <= 20; ++k) {
      const Vec3 p = w[i].pose.position + (w[i + 1].pose.position - w[i].pose.position) * (k / 20.0);
      EXPECT_GE(airspace_margin_m(a, p, home_z), r) << "leg " << i << " at " << p.transpose();
    }
  ASSERT_TRUE(s.plan.trajectory);
  const Trajectory& t = s.plan.trajectory->trajectory;
  double independent = std::numeric_limits<double>::infinity();
  for (double time = 0.0; time <= t.duration_s(); time += 0.05)
    independent = std::min(independent, airspace_margin_m(a, t.sample(time).position, home_z));
  EXPECT_GE(independent, r);
  EXPECT_NEAR(s.plan.trajectory->checks.min_airspace_margin_m, independent, 0.05);
  EXPECT_TRUE(s.plan.trajectory->violations.empty()) << ::testing::PrintToString(s.plan.trajectory->violations);
  // The top cap (z = 16) faces up: only poses above the ceiling see it. The points reported are
  // on it (or on the rim's voxels), and they hold most of the cap away from the rim.
  const auto& only = s.plan.viewpoints.airspace_only_points;
  ASSERT_FALSE(only.empty());
  EXPECT_GT(s.plan.viewpoints.unseen_airspace, 0);
  std::size_t cap_inner = 0, cap_inner_reported = 0;
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    const Vec3& p = scene.points[i];
    if (p.z() > 16.0 - 1e-6 && std::hypot(p.x(), p.y()) < 1.0) {
      ++cap_inner;
      cap_inner_reported += std::binary_search(only.begin(), only.end(), static_cast<std::uint32_t>(i));
    }
  }
  for (std::uint32_t i : only) EXPECT_GT(s.plan.viewpoints.map.occupied.resolution(), 16.0 - scene.points[i].z() - 1e-6) << i;
  ASSERT_GT(cap_inner, 20u);
  EXPECT_GE(cap_inner_reported, cap_inner * 4 / 5);  // measured: 46 of 50
  // Without the airspace nothing is seen only from forbidden space.
  const ScenePlan free = plan_scene(cloud_of(scene), cylinder_config(scene), [] { SceneOptions o; o.trajectory = false; o.evaluate = false; return o; }());
  EXPECT_EQ(free.plan.viewpoints.unseen_airspace, 0);
  EXPECT_TRUE(free.plan.viewpoints.airspace_only_points.empty());
}

TEST(AirspacePlan, AStartInForbiddenSpaceIsRefusedNamingTheLimit) {
  const auto scene = scenes::cylinder();
  const auto refusal = [&](const PlannerConfig& c) -> std::string {
    try {
      plan_scene(cloud_of(scene), c);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "NO ERROR";
  };
  PlannerConfig inside = cylinder_config(scene);
  inside.airspace.keep_out_boxes_m = {{0, 0, 0, 1, 1, 1}, {10, -1, -1, 13, 1, 1}};  // the start is (11.5, 0, 0)
  std::string m = refusal(inside);
  EXPECT_NE(m.find("inside airspace.keep_out_boxes_m[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("scene.start_m"), std::string::npos) << m;
  PlannerConfig outside = cylinder_config(scene);
  outside.airspace.fence_m = {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}, {-5, -5}};
  m = refusal(outside);
  EXPECT_NE(m.find("outside airspace.fence_m"), std::string::npos) << m;
  PlannerConfig near = cylinder_config(scene);
  near.airspace.keep_out_prisms = {{{{11.7, -1}, {13, -1}, {13, 1}, {11.7, 1}, {11.7, -1}}, -5.0, 5.0}};
  m = refusal(near);
  EXPECT_NE(m.find("0.20 m from airspace.keep_out_prisms[0], closer than scene.drone_radius_m"), std::string::npos) << m;
}

}  // namespace
}  // namespace fcplan
