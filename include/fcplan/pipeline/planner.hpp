// The planner: the paper's pipeline (Fig. 2) in order, each stage a library call whose result
// struct the next stage reads. Values in, a Plan out; no I/O.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/planning/coverage_path.hpp"
#include "fcplan/skeleton/decomposition.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"
#if FCPLAN_HAVE_PLANNING
#include "fcplan/planning/planner.hpp"
#endif
#if FCPLAN_HAVE_TRAJECTORY
#include "fcplan/trajectory/optimise.hpp"
#endif

namespace fcplan {

struct Plan;

// The stages of run_pipeline, in order.
enum class PipelineStage { kDecomposition, kViewpoints, kPlanning, kTrajectory };

struct PipelineOptions {
  bool trajectory = true;  // optimise the trajectory after the coverage path
  // Called after each stage with the plan so far (its result filled in), so that a caller can
  // report progress on a long run; no stage waits on it.
  std::function<void(PipelineStage, const Plan&)> on_stage;
};

struct Plan {
  DecompositionResult decomposition;  // paper IV
  ViewpointResult viewpoints;         // paper V; in flight order once planned
#if FCPLAN_HAVE_PLANNING
  std::optional<PlanningResult> planning;  // paper VI; path viewpoint indices refer to viewpoints
#endif
#if FCPLAN_HAVE_TRAJECTORY
  std::optional<TrajectoryResult> trajectory;
#endif
  double path_total_ms = 0.0;  // decomposition + map + viewpoints + planning (the paper's count)
  std::vector<std::string> stages_missing;

  const CoveragePath* path() const {
#if FCPLAN_HAVE_PLANNING
    return planning ? &planning->path : nullptr;
#else
    return nullptr;
#endif
  }
};

Plan run_pipeline(const SurfaceCloud& cloud, const PlannerConfig& config, const PipelineOptions& options = {});

// Reorders `viewpoints` into the order the path first visits them and renumbers the path's
// viewpoint indices to match (viewpoints.csv is written in flight order).
void order_viewpoints_by_flight(std::vector<Viewpoint>& viewpoints, CoveragePath& path);

}  // namespace fcplan
