// Sorties on a benchmark scene (issue 22): on Christ with a 70 s budget the split's estimates are
// optimistic for some sorties, whose missions as exported then exceed the budget; the split is made
// again until every sortie's checked flight and mission fit.
#include <gtest/gtest.h>

#include <set>

#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

TEST(SortiesScene, ASortieOverTheBudgetWhenFlownIsSplitAgainUntilAllFit) {
  if (!test::require_shared("scenes/christ_full.pcd")) return;
  PlannerConfig config;
  io::apply_config_file(config, (test::source_dir() / "configs" / "christ.yaml").string());
  // Christ's missions as exported take 1.2 to 2.5 times their trajectories (the shortest sorties
  // the most): at 70 s the first split's sorties overrun, and the split is made again until all fit.
  config.mission.flight_budget_s = 70.0;
  const auto input = io::read_cloud((test::shared_dir() / "scenes" / "christ_full.pcd").string());
  SceneOptions o;
  o.evaluate = false;
  const ScenePlan s = plan_scene(input.cloud, config, o);
  ASSERT_TRUE(s.plan.sorties);
  const SortiePlan& sp = *s.plan.sorties;
  EXPECT_GE(sp.recalibrations + sp.resplits, 1);  // the path this test is for
  std::set<int> visited;
  for (const Sortie& so : sp.sorties) {
    EXPECT_LE(so.duration_s(), config.mission.flight_budget_s);
    EXPECT_LE(so.mission_s, config.mission.flight_budget_s);
    EXPECT_TRUE(so.trajectory.violations.empty());
    for (int v : so.viewpoints) EXPECT_TRUE(visited.insert(v).second) << "viewpoint " << v << " flown twice";
  }
  EXPECT_EQ(visited.size(), s.plan.viewpoints.viewpoints.size());
  EXPECT_GE(static_cast<int>(sp.sorties.size()), sp.lower_bound_sorties);
}

}  // namespace
}  // namespace fcplan
