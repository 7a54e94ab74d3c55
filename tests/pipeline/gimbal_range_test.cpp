// The planner never plans a pitch outside the gimbal's range: viewpoints, trajectory and photos of a
// scene whose undersides the default range (up to +70 deg) looks up at.
#include <gtest/gtest.h>

#include <algorithm>

#include "fcplan/core/angles.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

struct PitchRange {
  double lo = 1e9, hi = -1e9;
  void add(double pitch_rad) {
    lo = std::min(lo, rad2deg(pitch_rad));
    hi = std::max(hi, rad2deg(pitch_rad));
  }
};

PitchRange planned_pitches(const PlannerConfig& config, const scenes::SyntheticScene& scene) {
  SurfaceCloud cloud;
  cloud.points = scene.points;
  SceneOptions options;
  options.evaluate = false;
  const ScenePlan s = plan_scene(cloud, config, options);
  PitchRange r;
  for (const auto& v : s.plan.viewpoints.viewpoints) r.add(v.pose.pitch_rad);
  for (const auto& t : s.plan.trajectory->samples) r.add(t.pitch_rad);
  for (const auto& p : s.plan.photos->photos) r.add(p.pose.pitch_rad);
  return r;
}

TEST(GimbalRange, APlanWithTheRangeMinus90ToPlus30HasNoPitchOutsideIt) {
  const scenes::SyntheticScene scene = scenes::t_junction();
  PlannerConfig config = test::demo_config(scene);
  config.seed = 3;
  config.trajectory.max_iterations = 30;
  // With the default gimbal the plan looks up past +30 deg: the scene needs the range.
  const PitchRange wide = planned_pitches(config, scene);
  ASSERT_GT(wide.hi, 30.5);
  config.camera.pitch_min_deg = -90.0;
  config.camera.pitch_max_deg = 30.0;
  const PitchRange narrow = planned_pitches(config, scene);
  EXPECT_GE(narrow.lo, -90.0 - 1e-9);
  EXPECT_LE(narrow.hi, 30.0 + 1e-9);
}

}  // namespace
}  // namespace fcplan
