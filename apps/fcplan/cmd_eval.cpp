// `fcplan eval`: the coverage metric of ../shared/BENCHMARK.md on a trajectory and/or a set of
// viewpoints: trajectory and viewpoint coverage, path length, execution time, minimum clearance and
// unsafe check points. Reads the project's trajectory.csv / viewpoints.csv and the original
// FC-Planner's trajectory text files. With --photos, the capture figures of a photos.csv (the
// report.json "capture" figures: views per point, triangulation angle, incidence, GSD).
#include <spdlog/spdlog.h>

#include <filesystem>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/pipeline/plan_scene.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/plan_folder.hpp"
#include "fcplan/io/plan_files.hpp"

namespace fcplan::app {
namespace {

struct EvalFlags {
  ConfigFlags config;
  std::string cloud_path, trajectory_path, viewpoints_path, photos_path;
  std::optional<double> every_s;
  std::optional<int> views;
  bool json = false;
};

template <class T> nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const eval::Metrics& m) {
  return {{"trajectory_coverage", or_null(m.trajectory_coverage)},
          {"viewpoint_coverage", or_null(m.viewpoint_coverage)},
          {"path_length_m", or_null(m.path_length_m)},
          {"execution_time_s", or_null(m.execution_time_s)},
          {"min_clearance_m", or_null(m.min_clearance_m)},
          {"unsafe_samples", or_null(m.unsafe_samples)},
          {"cloud_points", m.cloud_points},
          {"coverage_poses", m.coverage_poses},
          {"clearance_checks", m.clearance_checks},
          {"skipped_poses", m.skipped_poses},
          {"time_ms", m.time_ms}};
}

nlohmann::json to_json(const eval::CaptureMetrics& m) {
  nlohmann::json j = io::capture_metrics_json(m);
  j["time_ms"] = m.time_ms;
  return j;
}

void print_human(const eval::CaptureMetrics& m) {
  std::printf("%-22s%zu (at most %.0f in any 1 s)\n", "photos", m.photos, m.max_photos_per_s);
  std::printf("%-22s%.2f / %.2f / %.2f %%\n", "seen from >= 1/2/3", m.seen_1, m.seen_2, m.seen_3);
  if (m.min_views > 1 && m.min_triangulation_deg > 0.0)
    std::printf("%-22s%.2f %%  (by %d photos, two of them %g deg apart)\n", "covered", m.covered, m.min_views,
                m.min_triangulation_deg);
  else
    std::printf("%-22s%.2f %%  (by %d photo%s)\n", "covered", m.covered, m.min_views, m.min_views > 1 ? "s" : "");
  if (m.median_spread_deg) std::printf("%-22s%.1f deg\n", "median view spread", *m.median_spread_deg);
  if (m.median_incidence_deg)
    std::printf("%-22s%.1f deg (%.2f %% over 60 deg)\n", "median incidence", *m.median_incidence_deg,
                m.incidence_over_60.value_or(0.0));
  if (m.gsd) {
    std::printf("%-22s%.2f median, %.2f p95, %.2f max mm/px", "best GSD", m.gsd->median, m.gsd->p95, m.gsd->max);
    if (m.gsd->worse_than_target)
      std::printf(" (%.2f %% worse than %.2f)", *m.gsd->worse_than_target, *m.gsd->target);
    std::printf("\n");
  }
}

void print_human(const eval::Metrics& m, double every_s, double drone_radius_m) {
  auto line = [](const char* name, const std::optional<double>& v, const char* fmt) {
    if (!v) return;
    std::printf("%-22s", name);
    std::printf(fmt, *v);
    std::printf("\n");
  };
  std::printf("%-22s%zu\n", "cloud points", m.cloud_points);
  if (m.trajectory_coverage) {
    std::printf("%-22s%.2f %%  (%zu poses, one every %g s)\n", "trajectory coverage", *m.trajectory_coverage,
                m.coverage_poses, every_s);
  }
  line("viewpoint coverage", m.viewpoint_coverage, "%.2f %%");
  line("path length", m.path_length_m, "%.1f m");
  line("execution time", m.execution_time_s, "%.1f s");
  line("min clearance", m.min_clearance_m, "%.2f m");
  if (m.unsafe_samples)
    std::printf("%-22s%lld of %zu check points closer than %.2f m\n", "unsafe", *m.unsafe_samples, m.clearance_checks,
                drone_radius_m);
  if (m.skipped_poses) std::printf("%-22s%zu (a NaN or infinite field)\n", "skipped poses", m.skipped_poses);
}

int run(const EvalFlags& f) {
  // Without -c, the plan folder's own config.yaml (beside the trajectory or viewpoints file), so
  // that the metric uses the camera and radius the plan was made with.
  ConfigFlags flags = f.config;
  if (flags.config_path.empty()) {
    const std::string beside = !f.trajectory_path.empty()  ? f.trajectory_path
                               : !f.viewpoints_path.empty() ? f.viewpoints_path
                                                            : f.photos_path;
    const std::filesystem::path plan_config = std::filesystem::path(beside).parent_path() / "config.yaml";
    std::error_code ec;
    if (!beside.empty() && std::filesystem::is_regular_file(plan_config, ec)) {
      flags.config_path = plan_config.string();
      spdlog::info("using the plan's configuration {} (give -c to use another)", plan_config.string());
    }
  }
  PlannerConfig config = flags.load();
  if (f.every_s) config.eval.every_s = *f.every_s;
  if (f.views) config.capture.min_views = *f.views;
  config.validate();
  const auto threads = f.config.limit_threads();
  const io::CloudReadResult read = io::read_cloud(f.cloud_path);
  for (const auto& w : read.warnings) spdlog::warn("{}", w);
  std::vector<TimedPose> trajectory;
  std::vector<Pose> viewpoints;
  if (!f.trajectory_path.empty()) {
    trajectory = io::read_any_trajectory(f.trajectory_path);
    spdlog::info("trajectory {}: {} samples", f.trajectory_path, trajectory.size());
  }
  if (!f.viewpoints_path.empty()) {
    for (const auto& row : io::read_viewpoints_csv(f.viewpoints_path)) viewpoints.push_back(row.pose);
    spdlog::info("viewpoints {}: {}", f.viewpoints_path, viewpoints.size());
  }
  std::optional<eval::CaptureMetrics> capture;
  if (!f.photos_path.empty()) {
    std::vector<TimedPose> photos;
    for (const auto& row : io::read_photos_csv(f.photos_path)) photos.push_back({row.t_s, row.pose});
    spdlog::info("photos {}: {}", f.photos_path, photos.size());
    capture = evaluate_photos(read.cloud, photos, config);
  }
  if (trajectory.empty() && viewpoints.empty()) {
    if (f.json)
      std::cout << nlohmann::json{{"capture", to_json(*capture)}}.dump(2) << "\n";
    else
      print_human(*capture);
    return 0;
  }
  // Plan files are in the input cloud's frame, as evaluate_scene takes them.
  const eval::Metrics m = evaluate_scene(read.cloud, trajectory, viewpoints, config);
  spdlog::info("evaluated {} points in {:.1f} ms", m.cloud_points, m.time_ms);
  if (m.min_clearance_m && *m.min_clearance_m > 1000.0)
    spdlog::warn("the trajectory never comes within {:.1f} km of the cloud: is it in another frame (a plan of another "
                 "cloud, or local coordinates against a georeferenced cloud)?",
                 *m.min_clearance_m / 1000.0);
  if (m.unsafe_samples && *m.unsafe_samples > 0)
    spdlog::warn("{} check points lie closer than the drone radius ({} m)", *m.unsafe_samples,
                 config.scene.drone_radius_m);
  if (f.json) {
    nlohmann::json j = to_json(m);
    if (capture) j["capture"] = to_json(*capture);
    std::cout << j.dump(2) << "\n";
  } else {
    print_human(m, config.eval.every_s, config.scene.drone_radius_m);
    if (capture) print_human(*capture);
  }
  return 0;
}

}  // namespace

void register_eval(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Coverage, path length, execution time and clearance (BENCHMARK.md metric)");
  auto f = std::make_shared<EvalFlags>();
  f->config.add_to(cmd);
  cmd->add_option("cloud", f->cloud_path, "Evaluation cloud (for example ../shared/scenes/pipe.pcd)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* traj = cmd->add_option("--trajectory", f->trajectory_path,
                               "trajectory.csv or an FC-Planner trajectory .txt")
                   ->check(CLI::ExistingFile);
  auto* vps = cmd->add_option("--viewpoints", f->viewpoints_path, "viewpoints.csv")->check(CLI::ExistingFile);
  auto* photos = cmd->add_option("--photos", f->photos_path, "photos.csv: the capture figures of its photos")
                     ->check(CLI::ExistingFile);
  cmd->add_option("--views", f->views, "Photos a point needs to count as covered (capture.min_views)")
      ->check(CLI::Range(1, CaptureConfig::kMaxViews));
  cmd->add_option("--every", f->every_s, "Seconds between the trajectory poses taken for coverage (eval.every_s)")
      ->check(positive_number());
  cmd->add_flag("--json", f->json, "Print one JSON object (null where a figure does not apply)");
  // At least one of the inputs (several are allowed: then each one's figures are reported).
  cmd->callback([f, traj, vps, photos] {
    const int rc = guarded([&] {
      if (traj->count() == 0 && vps->count() == 0 && photos->count() == 0)
        throw InputError(
            "fcplan eval: nothing to evaluate; give --trajectory FILE, --viewpoints FILE, --photos FILE or several");
      return run(*f);
    });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
