// Every evaluation point no viewpoint sees gets exactly one reason, and constructed worlds get the
// reason they were built for.
#include <gtest/gtest.h>

#include <functional>
#include <numeric>

#include "fcplan/pipeline/coverage_shortfall.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/pipeline/scene_defaults.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"
#include "fcplan/viewpoints/steps.hpp"

namespace fcplan {
namespace {

using scenes::Box;

// A world's resolved config and viewpoint map (the map's layers as the viewpoint stage builds them,
// without the skeleton's internal rays: these worlds need none); `adjust` changes the config first.
struct World {
  std::vector<Vec3> cloud;
  PlannerConfig config;
  VoxelMap map;
};
World world(std::vector<Vec3> cloud, const Vec3& start, const std::function<void(PlannerConfig&)>& adjust = {}) {
  World w;
  w.cloud = std::move(cloud);
  w.config.scene.start_m = start;
  w.config.scene.has_ground = false;
  if (adjust) adjust(w.config);
  fit_defaults_to_scene(w.config, bounds_of(w.cloud), 0.2);
  const ViewpointStageConfig vpc(w.config);
  w.map = build_volumetric_map(w.cloud, vpc);
  mark_enclosed_space(w.map, w.config.scene.flight_floor_m());
  mark_airspace_limits(w.map, vpc);
  return w;
}

// Why the cloud point nearest `probe` would be unseen (the cloud is the evaluation cloud, its own
// occluders).
UnseenCause cause_at(const World& w, const Vec3& probe) {
  std::uint32_t nearest = 0;
  for (std::uint32_t i = 0; i < w.cloud.size(); ++i)
    if ((w.cloud[i] - probe).norm() < (w.cloud[nearest] - probe).norm()) nearest = i;
  EXPECT_LT((w.cloud[nearest] - probe).norm(), 0.15) << "no cloud point at the probe";
  return unseen_causes(w.cloud, {nearest}, w.cloud, w.map, w.config).at(0);
}

std::vector<Vec3> box_surface(const Box& b, double spacing = 0.1) {
  std::vector<Vec3> out;
  scenes::add_box_surface(b, spacing, out);
  return out;
}

// A plate 8 x 8 x 0.4 m floating in the open. Surfaces are sampled at half the metric's 0.2 m
// voxel: sampled at the voxel's size, a face leaves empty voxels that lines of sight pass through.
const Box kPlate{Vec3(-4, -4, 4.8), Vec3(4, 4, 5.2), true};
const Vec3 kTopCentre(0.0, 0.0, 5.2), kBottomCentre(0.0, 0.0, 4.8);

TEST(UnseenReasons, TheCountsAddUpAndTheCoverableIsCoveredOnTheDemoStructures) {
  for (const char* name : {"box_girder", "canopy", "lattice_tower"}) {
    const scenes::SyntheticScene scene = scenes::make_scene(name);
    SurfaceCloud cloud;
    cloud.points = scene.points;
    const PlannerConfig config = test::demo_config(scene);
    SceneOptions options;
    options.trajectory = false;
    const ScenePlan s = plan_scene(cloud, config, options);
    ASSERT_TRUE(s.unseen && s.metrics && s.metrics->viewpoint_coverage) << name;
    const UnseenReasons& u = *s.unseen;
    EXPECT_EQ(std::accumulate(std::begin(u.count), std::end(u.count), std::size_t{0}), u.unseen()) << name;
    std::size_t marked = 0;
    for (auto r : u.reason) marked += r != UnseenReasons::kSeen;
    EXPECT_EQ(marked, u.unseen()) << name;
    // The metric's viewpoint coverage is the share the classification found seen.
    EXPECT_NEAR(100.0 * static_cast<double>(u.seen) / static_cast<double>(u.points), *s.metrics->viewpoint_coverage, 1e-9)
        << name;
    EXPECT_GE(u.coverable_coverage(), *s.metrics->viewpoint_coverage) << name;
    // Issue 23's target: what a flight can see is covered, and no warning is due.
    EXPECT_GE(u.coverable_coverage(), 99.0) << name;
    EXPECT_EQ(static_cast<bool>(s.shortfall),
              *s.metrics->viewpoint_coverage < 100.0 * config.viewpoints.coverage_target - kShortfallMarginPct)
        << name;
  }
}

TEST(UnseenReasons, AFreePlateSeenFromNowhereIsNotChosen) {
  const World w = world(box_surface(kPlate), Vec3(0, -20, 5));
  EXPECT_EQ(cause_at(w, kTopCentre), UnseenCause::kNotChosen);
  EXPECT_EQ(cause_at(w, kBottomCentre), UnseenCause::kNotChosen);
}

TEST(UnseenReasons, AGimbalThatCannotLookUpMissesTheUnderside) {
  // Looking down by 30 degrees or more: the plate's underside is seen only looking up.
  const World w = world(box_surface(kPlate), Vec3(0, -20, 5), [](PlannerConfig& c) {
    c.camera.pitch_min_deg = -90.0;
    c.camera.pitch_max_deg = -30.0;
  });
  EXPECT_EQ(cause_at(w, kBottomCentre), UnseenCause::kGimbal);
  EXPECT_EQ(cause_at(w, kTopCentre), UnseenCause::kNotChosen);
}

TEST(UnseenReasons, AClearanceBeyondTheRangeLeavesOnlyPosesTooClose) {
  const World w = world(box_surface(kPlate), Vec3(0, -40, 5), [](PlannerConfig& c) {
    c.viewpoints.distance_m = 13.0;
    c.viewpoints.min_clearance_m = 12.0;  // the camera reaches 11 m
  });
  EXPECT_EQ(cause_at(w, kTopCentre), UnseenCause::kClearance);
}

TEST(UnseenReasons, AKeepOutAroundThePlateLeavesOnlyForbiddenPoses) {
  const World w = world(box_surface(kPlate), Vec3(0, -40, 5), [](PlannerConfig& c) {
    c.airspace.keep_out_boxes_m = {{-20.0, -20.0, -20.0, 20.0, 20.0, 30.0}};
  });
  EXPECT_EQ(cause_at(w, kTopCentre), UnseenCause::kAirspace);
}

TEST(UnseenReasons, TheUndersideOfASlabOnTheGroundIsEnclosed) {
  // A slab lying on the ground: its underside faces the ground.
  const World g = world(box_surface({Vec3(-4, -4, 0.0), Vec3(4, 4, 0.6), true}), Vec3(0, -20, 2), [](PlannerConfig& c) {
    c.scene.has_ground = true;
    c.scene.ground_z_m = 0.0;
  });
  EXPECT_EQ(cause_at(g, Vec3(0.0, 0.0, 0.0)), UnseenCause::kEnclosed);
  EXPECT_EQ(cause_at(g, Vec3(0.0, 0.0, 0.6)), UnseenCause::kNotChosen);
}

TEST(UnseenReasons, APointInACavitySmallerThanTheNearestPoseIsOccludedEverywhere) {
  // A 0.6 m cavity in a block of nested shells 0.2 m apart (a solid, as a scan of one would be
  // sampled): every candidate pose (the nearest 0.9 m from its point) lies beyond two shells.
  std::vector<Vec3> cloud;
  for (double h = 0.3; h < 1.6; h += 0.2)
    for (const Vec3& p : box_surface({Vec3(-h, -h, 5.0 - h), Vec3(h, h, 5.0 + h), true})) cloud.push_back(p);
  const World w = world(cloud, Vec3(0, -20, 5));
  EXPECT_EQ(cause_at(w, Vec3(0.0, 0.0, 4.7)), UnseenCause::kOccludedEverywhere);  // the cavity's floor
  EXPECT_EQ(cause_at(w, Vec3(0.0, 0.0, 3.5)), UnseenCause::kNotChosen);  // the block's underside
}

TEST(UnseenReasons, CoverableCoverageLeavesOutWhatNoFlightCouldSee) {
  UnseenReasons r;
  r.points = 100;
  r.seen = 80;
  r.count[static_cast<int>(UnseenCause::kEnclosed)] = 10;
  r.count[static_cast<int>(UnseenCause::kOccludedEverywhere)] = 5;
  r.count[static_cast<int>(UnseenCause::kNotChosen)] = 5;
  EXPECT_DOUBLE_EQ(r.coverable_coverage(), 100.0 * 80.0 / 85.0);
  r.seen = 0;
  r.points = 15;
  r.count[static_cast<int>(UnseenCause::kNotChosen)] = 0;
  EXPECT_DOUBLE_EQ(r.coverable_coverage(), 100.0);  // nothing coverable
}

}  // namespace
}  // namespace fcplan
