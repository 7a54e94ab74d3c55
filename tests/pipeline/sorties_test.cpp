// Sorties and fleets (issue 22) on synthetic scenes with known answers: a budget the single flight
// fits gives that flight as the one sortie; a tighter one gives sorties that each fit, from home to
// home, checked again here; a budget below the farthest round trip is refused before planning; two
// far towers and two drones give one tower each; two crossing drones are kept apart.
#include <gtest/gtest.h>

#include <set>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

SurfaceCloud cloud_of(const std::vector<Vec3>& points) {
  SurfaceCloud c;
  c.points = points;
  return c;
}

PlannerConfig closed_config(const Vec3& start) {
  PlannerConfig c = test::paper_config();
  c.scene.start_m = start;
  c.trajectory.max_iterations = 40;
  c.planning.return_home = true;
  return c;
}

SceneOptions quick() {
  SceneOptions o;
  o.evaluate = false;
  return o;
}

// Every sortie: within the budget, from home to home, no violation when checked again on its own,
// and together they visit every viewpoint exactly once.
void expect_sorties_fit(const ScenePlan& s, const std::vector<Vec3>& cloud, double budget_s) {
  ASSERT_TRUE(s.plan.sorties);
  const SortiePlan& sp = *s.plan.sorties;
  const KdTree tree(cloud);
  const TrajectoryStageConfig tc(s.local_config);
  std::multiset<int> visited;
  for (const Sortie& so : sp.sorties) {
    const Trajectory& t = so.trajectory.trajectory;
    if (budget_s > 0.0) {
      EXPECT_LE(t.duration_s(), budget_s);
      EXPECT_GT(so.mission_s, t.duration_s());  // the take-off and landing at least
      EXPECT_LE(so.mission_s, budget_s);        // the mission as exported fits the battery too
    }
    const Vec3 home = sp.homes_m[so.drone];
    EXPECT_LT((t.sample(0.0).position - home).norm(), 0.5);
    EXPECT_LT((t.sample(t.duration_s()).position - home).norm(), 0.5);
    const TrajectoryChecks checks = check_trajectory(t, tree, {}, {}, tc, tc.trajectory.advanced.check_dt_s);
    EXPECT_TRUE(violations_of(checks, t, tc).empty());
    EXPECT_TRUE(so.trajectory.violations.empty());
    visited.insert(so.viewpoints.begin(), so.viewpoints.end());
  }
  EXPECT_EQ(visited.size(), s.plan.viewpoints.viewpoints.size());
  EXPECT_EQ(std::set<int>(visited.begin(), visited.end()).size(), visited.size());
}

TEST(Sorties, ABudgetTheSingleFlightFitsGivesThatFlightAsTheOneSortie) {
  const auto scene = scenes::cylinder();
  const PlannerConfig today = closed_config(scene.start_m);
  const ScenePlan one = plan_scene(cloud_of(scene.points), today, quick());
  PlannerConfig budget = today;
  // The budget holds the single flight's mission as exported, which takes longer than its trajectory.
  budget.mission.flight_budget_s = 10.0 * one.plan.trajectory->execution_time_s;
  const double mission_s = plan_scene(cloud_of(scene.points), budget, quick()).plan.sorties->sorties.at(0).mission_s;
  EXPECT_GT(mission_s, one.plan.trajectory->execution_time_s + 1.0);
  budget.mission.flight_budget_s = mission_s + 1.0;
  const ScenePlan s = plan_scene(cloud_of(scene.points), budget, quick());
  ASSERT_TRUE(s.plan.sorties);
  ASSERT_EQ(s.plan.sorties->sorties.size(), 1u);
  ASSERT_TRUE(s.plan.trajectory);  // one flight: the whole-plan files stay
  const Sortie& only = s.plan.sorties->sorties[0];
  const auto& a = one.plan.trajectory->samples;
  const auto& b = only.trajectory.samples;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_s, b[i].t_s);
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].yaw_rad, b[i].yaw_rad);
  }
  EXPECT_EQ(only.start_s, 0.0);
  EXPECT_DOUBLE_EQ(s.plan.sorties->total_flight_s, one.plan.trajectory->execution_time_s);
  EXPECT_EQ(s.plan.sorties->lower_bound_sorties, 1);
  EXPECT_DOUBLE_EQ(only.mission_s, mission_s);

  // A budget the trajectory fits but its mission does not: sorties whose missions fit.
  budget.mission.flight_budget_s = one.plan.trajectory->execution_time_s + 1.0;
  const ScenePlan split = plan_scene(cloud_of(scene.points), budget, quick());
  EXPECT_GE(split.plan.sorties->sorties.size(), 2u);
  EXPECT_FALSE(split.plan.trajectory);
  EXPECT_FALSE(split.plan.photos);  // each sortie has its own
  expect_sorties_fit(split, scene.points, budget.mission.flight_budget_s);
}

TEST(Sorties, ATighterBudgetGivesSortiesThatEachFitFromHomeToHome) {
  scenes::SceneOptions tall;
  tall.length_m = 40.0;
  const auto scene = scenes::cylinder(tall);
  const PlannerConfig today = closed_config(scene.start_m);
  const ScenePlan one = plan_scene(cloud_of(scene.points), today, quick());
  const double single = one.plan.trajectory->execution_time_s;
  PlannerConfig budget = today;
  // Its missions as exported take half as long again (a photo waypoint every second, the take-off
  // and landing): 0.7 of the single flight's trajectory asks for more than the bound of 2 sorties.
  budget.mission.flight_budget_s = 0.7 * single;
  const ScenePlan s = plan_scene(cloud_of(scene.points), budget, quick());
  expect_sorties_fit(s, scene.points, budget.mission.flight_budget_s);
  const SortiePlan& sp = *s.plan.sorties;
  EXPECT_GE(static_cast<int>(sp.sorties.size()), 3);
  EXPECT_EQ(sp.lower_bound_sorties, 2);
  EXPECT_FALSE(s.plan.trajectory);  // several sorties: no whole-plan trajectory
  double total = 0.0, start = 0.0;
  for (const Sortie& so : sp.sorties) {
    EXPECT_EQ(so.drone, 0);
    // One drone flies them one after another, a battery swap on the ground between two.
    EXPECT_NEAR(so.start_s, start, kSeparationDt + 1e-9);
    start = so.start_s + so.duration_s() + budget.mission.swap_s;
    total += so.duration_s();
  }
  EXPECT_DOUBLE_EQ(sp.total_flight_s, total);
  EXPECT_NEAR(sp.makespan_s, start - budget.mission.swap_s, 1e-9);  // the last landing, swaps included
  EXPECT_GT(sp.total_flight_s, single);  // each sortie adds its legs home
}

TEST(Sorties, ANegativeSwapTimeIsRefusedByName) {
  PlannerConfig config = test::paper_config();
  config.mission.swap_s = -30.0;
  try {
    config.validate();
    FAIL() << "mission.swap_s = -30 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.swap_s"), std::string::npos) << e.what();
  }
}

TEST(Sorties, ABudgetBelowTheFarthestRoundTripIsRefusedBeforePlanning) {
  const auto scene = scenes::cylinder();
  PlannerConfig config = closed_config(scene.start_m);
  config.mission.flight_budget_s = 10.0;
  SceneOptions o = quick();
  bool planned = false;
  o.on_stage = [&](PipelineStage stage, const Plan&) { planned |= stage == PipelineStage::kPlanning; };
  try {
    plan_scene(cloud_of(scene.points), config, o);
    FAIL() << "a 10 s budget was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("mission.flight_budget_s = 10.0 s"), std::string::npos) << m;
    EXPECT_NE(m.find("farthest viewpoint, at ("), std::string::npos) << m;
    EXPECT_NE(m.find("needs at least"), std::string::npos) << m;
  }
  EXPECT_FALSE(planned);
}

TEST(Sorties, TwoFarTowersAndTwoDronesGiveOneTowerEach) {
  const std::vector<scenes::Tube> towers{{Vec3(-30, 0, 0), Vec3(-30, 0, 12), 1.5}, {Vec3(30, 0, 0), Vec3(30, 0, 12), 1.5}};
  PlannerConfig config = closed_config(Vec3(0, -12, 0));
  config.mission.drones = 2;
  const std::vector<Vec3> points = scenes::sample_tubes(towers, 0.25);
  const ScenePlan s = plan_scene(cloud_of(points), config, quick());
  expect_sorties_fit(s, points, 0.0);
  const SortiePlan& sp = *s.plan.sorties;
  ASSERT_EQ(sp.sorties.size(), 2u);
  std::set<int> drones, sides;
  for (const Sortie& so : sp.sorties) {
    drones.insert(so.drone);
    std::set<int> side;
    for (int v : so.viewpoints) side.insert(s.plan.viewpoints.viewpoints[v].pose.position.x() > 0.0 ? 1 : -1);
    EXPECT_EQ(side.size(), 1u) << "a sortie visits both towers";
    sides.insert(*side.begin());
    EXPECT_LT(so.start_s, 30.0);  // both fly at once, the second after a short wait at most
  }
  EXPECT_EQ(drones.size(), 2u);
  EXPECT_EQ(sides.size(), 2u);
  EXPECT_GE(sp.min_separation_m, config.mission.separation_m);
  EXPECT_LT(sp.makespan_s, 0.75 * sp.one_flight_s);
}

// With one home beside each tower, each drone flies the tower beside its home.
TEST(Sorties, OneHomePerDroneFliesTheTowerBesideIt) {
  const std::vector<scenes::Tube> towers{{Vec3(-30, 0, 0), Vec3(-30, 0, 12), 1.5}, {Vec3(30, 0, 0), Vec3(30, 0, 12), 1.5}};
  PlannerConfig config = closed_config(Vec3(0, -12, 0));
  config.mission.drones = 2;
  config.mission.homes_m = {{30, -12, 0}, {-30, -12, 0}};  // drone 1 by the +x tower, drone 2 by the -x one
  const std::vector<Vec3> points = scenes::sample_tubes(towers, 0.25);
  const ScenePlan s = plan_scene(cloud_of(points), config, quick());
  expect_sorties_fit(s, points, 0.0);
  const SortiePlan& sp = *s.plan.sorties;
  ASSERT_EQ(sp.sorties.size(), 2u);
  for (const Sortie& so : sp.sorties)
    for (int v : so.viewpoints)
      EXPECT_EQ(s.plan.viewpoints.viewpoints[v].pose.position.x() > 0.0, so.drone == 0) << "drone " << so.drone;
  EXPECT_EQ(sp.waits_s, 0.0);  // far apart all the time
}

// A straight flight from a to b at constant speed, `duration_s` long.
Trajectory straight(const Vec3& a, const Vec3& b, double duration_s) {
  TrajectoryPiece p;
  p.duration_s = duration_s;
  p.coefficients.block<1, 3>(0, 0) = a.transpose();
  p.coefficients.block<1, 3>(1, 0) = ((b - a) / duration_s).transpose();
  return Trajectory({p});
}

TEST(Separation, TwoCrossingDronesAreKeptApart) {
  // Both pass the origin at t = 10 s when started together.
  const Trajectory east = straight(Vec3(-20, 0, 5), Vec3(20, 0, 5), 20.0);
  const Trajectory north = straight(Vec3(0, -20, 5), Vec3(0, 20, 5), 20.0);
  const DroneSchedule together = separate_drones({&east, &north}, {0, 0}, 5.0);  // one drone: one after the other
  EXPECT_DOUBLE_EQ(together.start_s[1], 20.0);
  const DroneSchedule swapped = separate_drones({&east, &north}, {0, 0}, 5.0, 45.0);  // and a 45 s battery swap
  EXPECT_DOUBLE_EQ(swapped.start_s[1], 65.0);
  EXPECT_DOUBLE_EQ(swapped.makespan_s, 85.0);
  EXPECT_DOUBLE_EQ(swapped.waits_s, 0.0);  // a swap is not a wait for separation
  const DroneSchedule apart = separate_drones({&east, &north}, {0, 1}, 5.0);
  EXPECT_EQ(apart.start_s[0], 0.0);
  EXPECT_GT(apart.start_s[1], 0.0);
  EXPECT_LT(apart.start_s[1], 20.0);  // a wait, not the whole flight
  // Checked again here, on a clock of its own.
  double nearest = std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= apart.makespan_s; t += 0.05) {
    if (t < apart.start_s[1] || t > apart.start_s[1] + 20.0 || t > 20.0) continue;
    nearest = std::min(nearest, (east.sample(t).position - north.sample(t - apart.start_s[1]).position).norm());
  }
  EXPECT_GE(nearest, 5.0 - 0.2);  // between the 0.1 s samples, by at most 2 m/s x 0.05 s each
  EXPECT_GE(apart.min_separation_m, 5.0);
  EXPECT_NEAR(apart.waits_s, apart.start_s[1], 1e-9);
}

TEST(Sorties, AHomeInForbiddenAirspaceIsRefusedByName) {
  const auto scene = scenes::cylinder();
  PlannerConfig config = closed_config(scene.start_m);
  config.mission.drones = 2;
  config.mission.homes_m = {{scene.start_m.x(), scene.start_m.y(), scene.start_m.z()}, {-11.5, 0, 0}};
  config.airspace.keep_out_boxes_m = {{-13.0, -2.0, -1.0, -10.0, 2.0, 5.0}};
  try {
    plan_scene(cloud_of(scene.points), config, quick());
    FAIL() << "a home inside a keep-out box was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.homes_m[1] = [-11.50, 0.00, 0.00] lies inside airspace.keep_out_boxes_m"),
              std::string::npos)
        << e.what();
  }
}

TEST(Sorties, AHomeInsideTheStructureIsRefusedByName) {
  const auto scene = scenes::cylinder();
  PlannerConfig config = closed_config(scene.start_m);
  config.mission.flight_budget_s = 1000.0;
  config.mission.home_m = Vec3(0, 0, 8);  // on the cylinder's axis
  try {
    plan_scene(cloud_of(scene.points), config, quick());
    FAIL() << "a home inside the cylinder was accepted";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.home_m = (0.0, 0.0, 8.0) lies inside the structure"), std::string::npos)
        << e.what();
  }
}

TEST(Sorties, HomesMustMatchTheDrones) {
  PlannerConfig config = test::paper_config();
  config.mission.drones = 3;
  config.mission.homes_m = {{0, 0, 0}, {5, 0, 0}};
  try {
    config.validate();
    FAIL() << "two homes for three drones were accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.homes_m has 2 homes for mission.drones = 3"), std::string::npos);
  }
}

}  // namespace
}  // namespace fcplan
