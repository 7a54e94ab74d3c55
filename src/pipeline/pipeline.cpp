#include "fcplan/pipeline/pipeline.hpp"

#include "fcplan/capture/multiview.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/viewpoints/multiview_repair.hpp"

namespace fcplan {
namespace {

using StageDone = std::function<void(PipelineStage)>;

// VI: the coverage path over the plan's viewpoints, which then take its order.
void plan_path(Plan& plan, const PlannerConfig& config, const StageDone& done) {
  plan.planning = plan_coverage_path(plan.viewpoints.viewpoints, plan.decomposition.skeleton, plan.viewpoints.map,
                                     PlanningStageConfig(config));
  plan.path_total_ms += plan.planning.timing.total_ms;
  order_viewpoints_by_flight(plan.viewpoints.viewpoints, plan.planning.path);
  done(PipelineStage::kPlanning);
}

// VI, end: the trajectory along the path, and its photos.
void fly(Plan& plan, const SurfaceCloud& cloud, const PlannerConfig& config, const StageDone& done) {
  plan.trajectory = optimise_trajectory(plan.planning.path, plan.viewpoints.map.inflated, cloud.points,
                                        TrajectoryStageConfig(config));
  done(PipelineStage::kTrajectory);
  // Split into several sorties, the single flight takes no photos: each sortie takes its own.
  if (config.mission.split() && !fits_one_flight(plan.trajectory->execution_time_s, config)) return;
  const SparseOccupancy surface = SparseOccupancy::of_points(cloud.points, *config.scene.map_resolution_m);
  const TimedFlight flight = timed_flight(*plan.trajectory, plan.planning.path);
  plan.photos = schedule_photos(flight, surface, CaptureStageConfig(config));
  // For the mission's camera runs, photos spaced evenly between viewpoints; with photos for the
  // points short of the multi-view rule, only where that keeps the points seen by min_views photos.
  if (config.capture.min_views > 1) {
    add_photos_for_views(*plan.photos, flight, cloud.points, CaptureStageConfig(config), *config.eval.voxel_m);
    space_photos_evenly(*plan.photos, flight, surface, CaptureStageConfig(config),
                        ViewsKept(*plan.photos, cloud.points, CaptureStageConfig(config), *config.eval.voxel_m));
  } else {
    space_photos_evenly(*plan.photos, flight, surface, CaptureStageConfig(config));
  }
  done(PipelineStage::kPhotos);
}

// capture.advanced.repair_viewpoints: viewpoints for what the photos leave short of the multi-view
// rule, then the path, the trajectory and the photos again. When it adds any, everything up to
// the new path counts toward the computation to the path.
void repair_for_views(Plan& plan, const SurfaceCloud& cloud, const PlannerConfig& config, const StageDone& done) {
  const MultiViewRule rule{config.capture.min_views, config.capture.min_triangulation_deg};
  std::vector<Pose> photos;
  for (const Photo& p : plan.photos->photos) photos.push_back(p.pose);
  MultiViewRepair repair = repair_multiview(cloud, plan.viewpoints, photos, ViewpointStageConfig(config), rule);
  plan.viewpoints.time_ms += repair.time_ms;
  plan.viewpoints.steps.push_back({"multi-view repair (capture.min_views)", static_cast<int>(repair.added.size()),
                                   repair.repaired_points, repair.candidates, 0, repair.time_ms});
  if (repair.added.empty()) return;
  plan.path_total_ms += plan.trajectory->time_ms + plan.photos->time_ms + repair.time_ms;
  for (Viewpoint& v : repair.added) {
    ++plan.viewpoints.count_per_subspace[static_cast<std::size_t>(v.subspace)];
    plan.viewpoints.viewpoints.push_back(v);
  }
  done(PipelineStage::kViewpoints);
  plan_path(plan, config, done);
  fly(plan, cloud, config, done);
}

}  // namespace

Plan run_pipeline(const SurfaceCloud& cloud, const PlannerConfig& config, const PipelineOptions& options) {
  config.validate();
  if (cloud.points.empty()) throw PlanningError("the cloud has no points");
  Plan plan;
  const StageDone done = [&](PipelineStage stage) {
    if (options.on_stage) options.on_stage(stage, plan);
  };
  plan.decomposition = decompose(cloud, config.skeleton);  // IV
  plan.path_total_ms = plan.decomposition.time_ms;
  done(PipelineStage::kDecomposition);
  plan.viewpoints = generate_viewpoints(cloud, plan.decomposition, ViewpointStageConfig(config));  // V
  plan.path_total_ms += plan.viewpoints.map_time_ms + plan.viewpoints.time_ms;
  done(PipelineStage::kViewpoints);
  // Sorties start and end at home: the single flight they are cut from is closed, from there.
  PlannerConfig flight = config;
  if (config.mission.split()) {
    check_homes(plan.viewpoints.map, config, options.input_offset_m);
    check_flight_budget(plan.viewpoints.viewpoints, config, options.input_offset_m);
    flight.planning.return_home = true;
    flight.scene.start_m = mission_home(config);
  }
  plan_path(plan, flight, done);
  if (!options.trajectory) return plan;
  fly(plan, cloud, flight, done);
  if (plan.photos && config.capture.min_views > 1 && config.capture.advanced.repair_viewpoints)
    repair_for_views(plan, cloud, flight, done);
  if (config.mission.split()) {
    plan.sorties = plan_sorties(plan, cloud.points, flight);
    if (plan.sorties->sorties.size() > 1) {  // each sortie has its own trajectory and photos
      plan.trajectory.reset();
      plan.photos.reset();
    }
    done(PipelineStage::kSorties);
  }
  return plan;
}


void order_viewpoints_by_flight(std::vector<Viewpoint>& viewpoints, CoveragePath& path) {
  std::vector<int> new_index(viewpoints.size(), -1);
  std::vector<Viewpoint> ordered;
  ordered.reserve(viewpoints.size());
  for (Waypoint& w : path.waypoints) {
    if (w.viewpoint < 0) continue;
    if (w.viewpoint >= static_cast<int>(viewpoints.size())) throw PlanningError("path refers to a viewpoint that does not exist");
    int& ni = new_index[w.viewpoint];
    if (ni < 0) {
      ni = static_cast<int>(ordered.size());
      ordered.push_back(viewpoints[w.viewpoint]);
    }
    w.viewpoint = ni;
  }
  // Viewpoints the path does not visit (none, for a complete planner) keep their order at the end.
  for (std::size_t i = 0; i < viewpoints.size(); ++i)
    if (new_index[i] < 0) ordered.push_back(viewpoints[i]);
  viewpoints = std::move(ordered);
}

}  // namespace fcplan
