// The pipeline: the paper's stages (Fig. 2) in order, each a library call whose result struct the
// next stage reads, on a cloud and a config that are both in the planner's local frame and fully
// resolved. Values in, a Plan out; no I/O. plan_scene (plan_scene.hpp) is the call for a user's
// cloud and config: it resolves them first.
#pragma once

#include <functional>
#include <optional>

#include "fcplan/capture/photos.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/pipeline/sorties.hpp"
#include "fcplan/planning/planner.hpp"
#include "fcplan/skeleton/decomposition.hpp"
#include "fcplan/trajectory/optimise.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

struct Plan;

// The stages of run_pipeline, in order.
// kSorties only when the config splits the flight (mission.flight_budget_s, mission.drones); then
// kPhotos only when the single flight is the one sortie (each of several takes its own photos).
enum class PipelineStage { kDecomposition, kViewpoints, kPlanning, kTrajectory, kPhotos, kSorties };

struct PipelineOptions {
  bool trajectory = true;  // optimise the trajectory after the coverage path
  // Called after each stage with the plan so far (its result filled in), so that a caller can
  // report progress on a long run; no stage waits on it.
  std::function<void(PipelineStage, const Plan&)> on_stage;
  Vec3 input_offset_m = Vec3::Zero();  // positions in messages are shown in the input frame (local + this)
};

struct Plan {
  DecompositionResult decomposition;      // paper IV
  ViewpointResult viewpoints;             // paper V; in flight order once planned
  PlanningResult planning;                // paper VI; path viewpoint indices refer to viewpoints
  std::optional<TrajectoryResult> trajectory;  // unless PipelineOptions::trajectory is false
  std::optional<PhotoSchedule> photos;         // along the trajectory (photos.csv)
  // With mission.flight_budget_s or mission.drones > 1: the sorties. The plan's own path is then the
  // single closed flight they are cut from; with more than one sortie its trajectory and photos
  // are left out (each sortie has its own).
  std::optional<SortiePlan> sorties;
  double path_total_ms = 0.0;  // decomposition + map + viewpoints + planning (the paper's count); with
                               // a multi-view repair, the first trajectory and photos and the repair too

  const CoveragePath& path() const { return planning.path; }
};

// Throws ConfigError when a value the stages need is unset (plan_scene derives them).
Plan run_pipeline(const SurfaceCloud& cloud, const PlannerConfig& config, const PipelineOptions& options = {});

// Reorders `viewpoints` into the order the path first visits them and renumbers the path's
// viewpoint indices to match (viewpoints.csv is written in flight order).
void order_viewpoints_by_flight(std::vector<Viewpoint>& viewpoints, CoveragePath& path);

}  // namespace fcplan
