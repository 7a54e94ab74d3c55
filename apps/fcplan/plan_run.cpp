#include "plan_run.hpp"

#include <spdlog/spdlog.h>

#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/pipeline/plan_scene.hpp"

namespace fcplan::app {
namespace {

// Each stage's result as it comes: a large cloud takes minutes.
void log_stage(PipelineStage stage, const Plan& p, double read_ms) {
  switch (stage) {
    case PipelineStage::kDecomposition:
      spdlog::info("decomposition: {} subspace{} ({:.1f} ms)", p.decomposition.decomposition.subspace_count,
                   p.decomposition.decomposition.subspace_count == 1 ? "" : "s", p.decomposition.time_ms);
      break;
    case PipelineStage::kViewpoints:
      spdlog::info("viewpoints: {} ({:.1f} ms)", p.viewpoints.viewpoints.size(), p.viewpoints.map_time_ms + p.viewpoints.time_ms);
      break;
    case PipelineStage::kPlanning:
      spdlog::info("coverage path: {:.1f} m ({:.1f} ms); cloud to coverage path {:.1f} ms", p.planning.path.length_m,
                   p.planning.timing.total_ms, read_ms + p.path_total_ms);
      break;
    case PipelineStage::kTrajectory:
      spdlog::info("trajectory: {:.1f} s of flight ({:.1f} ms)", p.trajectory->execution_time_s, p.trajectory->time_ms);
      break;
    case PipelineStage::kPhotos:
      spdlog::info("photos: {} ({} at viewpoints, {} between; {:.1f} ms)", p.photos->photos.size(),
                   p.photos->at_viewpoints, p.photos->between, p.photos->time_ms);
      break;
    case PipelineStage::kSorties: {
      const SortiePlan& s = *p.sorties;
      spdlog::info("sorties: {} on {} drone{}, {:.1f} s of flight in all, makespan {:.1f} s (lower bound {:.1f} s, "
                   "gap {:.1f} %; {:.1f} ms)",
                   s.sorties.size(), s.homes_m.size(), s.homes_m.size() == 1 ? "" : "s", s.total_flight_s,
                   s.makespan_s, s.lower_bound_s, 100.0 * s.gap, s.time_ms);
      break;
    }
  }
}

}  // namespace

int run_and_write(const PlanRequest& rq) {
  const std::string& name = rq.source.path;
  for (const auto& w : rq.source.warnings) spdlog::warn("{}: {}", name, w);
  // An --out that may not be replaced is refused before the run does its work.
  io::PlanFolderOptions folder{rq.view, {}};
  if (rq.source.from_file) folder.inputs.emplace_back(name);
  if (!rq.source.eval_path.empty()) folder.inputs.emplace_back(rq.source.eval_path);
  io::StagedDir::check(rq.out_dir, folder.inputs);

  SceneOptions options;
  options.trajectory = rq.trajectory;
  options.evaluate = rq.evaluate;
  options.eval_cloud = rq.eval_cloud;
  options.on_setup = [&](const ScenePlan& s) {
    for (const auto& d : s.derived) spdlog::info("derived {}", d.text());
    for (const auto& o : s.camera_overrides) spdlog::info("{}", o);
    spdlog::info("{}: {} points, planning", name, rq.cloud.points.size());
  };
  options.on_stage = [&](PipelineStage stage, const Plan& p) { log_stage(stage, p, rq.source.read_ms); };
  const ScenePlan scene = [&] {
    try {
      return plan_scene(rq.cloud, rq.config, options);
    } catch (const InputError& e) {
      throw InputError(name + ": " + e.what());  // the cloud itself is wrong (its units): name the file
    }
  }();
  if (scene.metrics) {
    const eval::Metrics& m = *scene.metrics;
    if (m.viewpoint_coverage) spdlog::info("viewpoint coverage {:.2f} %", *m.viewpoint_coverage);
    if (m.trajectory_coverage)
      spdlog::info("trajectory coverage {:.2f} %, {:.1f} m, {:.1f} s", *m.trajectory_coverage,
                   m.path_length_m.value_or(0.0), m.execution_time_s.value_or(0.0));
  }

  if (scene.shortfall) spdlog::warn("{}", scene.shortfall->text());
  const io::PlanFolderResult written = io::write_plan_folder(rq.out_dir, rq.cloud, scene, rq.source, folder);
  if (written.rejected) {
    for (const auto& v : written.violations) spdlog::error("trajectory check failed: {}", v);
    spdlog::error("the plan breaks the limits above; it was written to {} for inspection, not to {}",
                  written.dir.string(), written.final_dir.string());
    return 5;
  }
  spdlog::info("wrote {}", rq.out_dir.string());
  return 0;
}

}  // namespace fcplan::app
