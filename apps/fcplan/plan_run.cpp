#include "plan_run.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/geometry/point_spacing.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/io/decomposition_file.hpp"
#include "fcplan/io/view_html.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/pipeline/scene_defaults.hpp"
#include "plan_view.hpp"
#if FCPLAN_HAVE_TRAJECTORY && __has_include("fcplan/io/trajectory_files.hpp")
#define FCPLAN_TRAJECTORY_FILES 1
#include "fcplan/io/trajectory_files.hpp"
#else
#define FCPLAN_TRAJECTORY_FILES 0
#endif

namespace fcplan::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

template <class T>
json opt(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json metrics_json(const eval::Metrics& m) {
  return {{"trajectory_coverage", opt(m.trajectory_coverage)}, {"viewpoint_coverage", opt(m.viewpoint_coverage)},
          {"path_length_m", opt(m.path_length_m)},             {"execution_time_s", opt(m.execution_time_s)},
          {"min_clearance_m", opt(m.min_clearance_m)},         {"unsafe_samples", opt(m.unsafe_samples)}};
}

// The config as JSON with typed values (numbers, booleans, strings, [x, y, z]).
json config_json(const PlannerConfig& config_in) {
  PlannerConfig config = config_in;
  json out;
  out["seed"] = config.seed;
  config.visit_sections([&](const char* section, auto& s) {
    s.visit([&](const char* name, auto& field) {
      using T = std::decay_t<decltype(field)>;
      if constexpr (std::is_same_v<T, Vec3>) out[section][name] = vec(field);
      else out[section][name] = field;
    });
  });
  return out;
}

std::vector<io::Rgb> colours_of(const std::vector<int>& ids) {
  std::vector<io::Rgb> c(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) c[i] = io::palette(ids[i]);
  return c;
}

std::vector<Vec3> shifted(const std::vector<Vec3>& pts, const Vec3& offset) {
  std::vector<Vec3> out(pts);
  for (Vec3& p : out) p += offset;
  return out;
}

}  // namespace

int run_and_write(PlanRequest& rq) {
  SurfaceCloud& cloud = rq.input.cloud;
  const Vec3 offset = cloud.offset_m;
  for (const auto& w : rq.input.warnings) spdlog::warn("{}: {}", rq.input_name, w);

  // Scale-dependent defaults for the fields the user left unset (presets set them all).
  const double spacing = median_spacing(cloud.points, 20000);
  // The config is in the input frame; the planner works in the local frame.
  PlannerConfig config = rq.config;
  config.scene.start_m -= offset;
  config.scene.ground_z_m -= offset.z();  // a height in either frame, whether has_ground is set yet or derived
  const Aabb cloud_bounds = bounds_of(cloud.points);  // local frame
  const auto derived = fit_defaults_to_scene(config, rq.user_keys, cloud_bounds, spacing, offset);
  for (const auto& d : derived) spdlog::info("derived {}", d);
  config.validate();
  // A start far from the structure is a start in another frame (the local one, say, for a UTM
  // cloud): its first leg would be searched over a grid kilometres wide, for minutes.
  {
    const Vec3 outside = (cloud_bounds.min - config.scene.start_m).cwiseMax(config.scene.start_m - cloud_bounds.max).cwiseMax(Vec3::Zero());
    const double far = std::max(2000.0, 20.0 * cloud_bounds.extent().maxCoeff());
    if (outside.norm() > far) {
      std::ostringstream m;
      const Vec3 start = config.scene.start_m + offset, lo = cloud_bounds.min + offset, hi = cloud_bounds.max + offset;
      m << std::fixed << std::setprecision(1) << "scene.start_m = [" << start.x() << ", " << start.y() << ", " << start.z()
        << "] is " << outside.norm() / 1000.0 << " km from the structure (bounds [" << lo.x() << ", " << lo.y() << ", "
        << lo.z() << "] .. [" << hi.x() << ", " << hi.y() << ", " << hi.z()
        << "]); set scene.start_m to the take-off point, in the cloud's own frame";
      throw InputError(m.str());
    }
  }
  // What the run used, in the input frame: config.yaml and report.json's parameters, so that
  // `fcplan plan CLOUD -c <plan>/config.yaml` plans the same again.
  PlannerConfig used = config;
  used.scene.start_m += offset;
  used.scene.ground_z_m += offset.z();

  // An --out that may not be replaced is refused before the run does its work.
  std::vector<std::filesystem::path> inputs;
  if (rq.input.format != "synthetic") inputs.emplace_back(rq.input_name);
  if (rq.eval_cloud) inputs.emplace_back(rq.eval_name);
  io::StagedDir::check(rq.out_dir, inputs);

  spdlog::info("{}: {} points, planning", rq.input_name, cloud.points.size());
  // Each stage's result as it comes: a large cloud takes minutes.
  PipelineOptions options{rq.trajectory, {}};
  options.on_stage = [&](PipelineStage stage, const Plan& p) {
    switch (stage) {
      case PipelineStage::kDecomposition:
        spdlog::info("decomposition: {} subspace{} ({:.1f} ms)", p.decomposition.decomposition.subspace_count,
                     p.decomposition.decomposition.subspace_count == 1 ? "" : "s", p.decomposition.time_ms);
        break;
      case PipelineStage::kViewpoints:
        spdlog::info("viewpoints: {} ({:.1f} ms)", p.viewpoints.viewpoints.size(),
                     p.viewpoints.map_time_ms + p.viewpoints.time_ms);
        break;
      case PipelineStage::kPlanning:
#if FCPLAN_HAVE_PLANNING
        spdlog::info("coverage path: {:.1f} m ({:.1f} ms); cloud to coverage path {:.1f} ms", p.planning->path.length_m,
                     p.planning->timing.total_ms, rq.read_ms + p.path_total_ms);
#endif
        break;
      case PipelineStage::kTrajectory:
#if FCPLAN_HAVE_TRAJECTORY
        spdlog::info("trajectory: {:.1f} s of flight ({:.1f} ms)", p.trajectory->execution_time_s, p.trajectory->time_ms);
#endif
        break;
    }
  };
  Plan plan = run_pipeline(cloud, config, options);
  const double path_total_ms = rq.read_ms + plan.path_total_ms;

  // Evaluation on the evaluation cloud (the input by default), in the local frame.
  eval::Metrics metrics;
  double eval_ms = 0.0;
  std::vector<Vec3> eval_points;
  const bool have_viewpoints = FCPLAN_HAVE_VIEWPOINTS;
  if (rq.evaluate && have_viewpoints) {
    const auto t0 = Clock::now();
    if (rq.eval_cloud) eval_points = shifted(rq.eval_cloud->cloud.points, rq.eval_cloud->cloud.offset_m - offset);
    const std::vector<Vec3>& pts = rq.eval_cloud ? eval_points : cloud.points;
    std::vector<Pose> vps;
    for (const auto& v : plan.viewpoints.viewpoints) vps.push_back(v.pose);
    std::vector<TimedPose> trajectory;
#if FCPLAN_HAVE_TRAJECTORY
    if (plan.trajectory)
      for (const auto& st : plan.trajectory->samples) trajectory.push_back({st.t_s, {st.position, st.pitch_rad, st.yaw_rad}});
#endif
    metrics = eval::evaluate(pts, trajectory, vps, config);
    eval_ms = ms_since(t0);
    if (metrics.viewpoint_coverage) spdlog::info("viewpoint coverage {:.2f} %", *metrics.viewpoint_coverage);
    if (metrics.trajectory_coverage)
      spdlog::info("trajectory coverage {:.2f} %, {:.1f} m, {:.1f} s", *metrics.trajectory_coverage,
                   metrics.path_length_m.value_or(0.0), metrics.execution_time_s.value_or(0.0));
  }

  // The plan folder: written to a temporary folder, moved into place only when complete.
  io::StagedDir dir(rq.out_dir, inputs);
  std::vector<io::ViewpointRow> vrows;
  for (const auto& v : plan.viewpoints.viewpoints) {
    io::ViewpointRow r{v.pose, v.subspace};
    r.pose.position += offset;
    vrows.push_back(r);
  }
  if (have_viewpoints) io::write_viewpoints_csv(dir.path("viewpoints.csv").string(), vrows);
  if (plan.path()) {
    std::vector<Waypoint> w = plan.path()->waypoints;
    for (auto& p : w) p.pose.position += offset;
    io::write_path_csv(dir.path("path.csv").string(), w);
  }
  std::vector<std::string> violations;
#if FCPLAN_HAVE_TRAJECTORY
  if (plan.trajectory) {
    violations = plan.trajectory->violations;
#if FCPLAN_TRAJECTORY_FILES
    auto samples = io::trajectory_csv_samples(plan.trajectory->samples);
    for (auto& smp : samples) smp.pose.position += offset;
    io::write_trajectory_csv(dir.path("trajectory.csv").string(), samples);
    io::write_trajectory_pieces_json(dir.path("trajectory_pieces.json"), plan.trajectory->trajectory);
#endif
  }
#endif
  const Skeleton& sk = plan.decomposition.skeleton;
  std::vector<int> vertex_branch(sk.vertices.size(), 0);
  for (std::size_t b = 0; b < sk.branches.size(); ++b)
    for (int v : sk.branches[b]) vertex_branch[v] = static_cast<int>(b);
  io::write_ply_lines(dir.path("skeleton.ply").string(), shifted(sk.vertices, offset), sk.edges, colours_of(vertex_branch));
  io::write_ply_points(dir.path("subspaces.ply").string(), shifted(cloud.points, offset),
                       colours_of(plan.decomposition.decomposition.subspace_of_point));
  io::write_text_file(dir.path("config.yaml"), io::to_yaml(used));

  json report;
  report["schema_version"] = 1;
  report["fcplan_version"] = FCPLAN_VERSION;
  report["seed"] = config.seed;
  const bool from_file = rq.input.format != "synthetic";
  report["input"] = {{"path", rq.input_name},
                     {"cloud", from_file ? std::filesystem::absolute(rq.input_name).string() : std::string()},
                     {"name", rq.display_name.empty() ? std::filesystem::path(rq.input_name).stem().string() : rq.display_name},
                     {"format", rq.input.format}, {"encoding", rq.input.encoding},
                     {"points", cloud.points.size()}, {"dropped", rq.input.dropped}, {"offset_m", vec(offset)},
                     {"bounds_min", vec(cloud_bounds.min + offset)},
                     {"bounds_max", vec(cloud_bounds.max + offset)}, {"spacing_m", spacing},
                     {"warnings", rq.input.warnings}};
  report["eval_cloud"] = {{"path", rq.eval_cloud ? rq.eval_name : rq.input_name},
                          {"points", rq.eval_cloud ? eval_points.size() : cloud.points.size()}};
  report["parameters"] = config_json(used);
  report["derived_parameters"] = derived;
  const auto& vr = plan.viewpoints;
  report["counts"] = {{"points", cloud.points.size()},
                      {"subspaces", plan.decomposition.decomposition.subspace_count},
                      {"skeleton_vertices", sk.vertices.size()},
                      {"joints", sk.joints.size()},
                      {"viewpoints", vr.viewpoints.size()},
                      {"enclosed_voxels", vr.enclosed_voxels},
                      {"viewpoints_per_subspace", vr.count_per_subspace},
                      {"waypoints", plan.path() ? json(plan.path()->waypoints.size()) : json(nullptr)}};
  json steps = json::array();
  for (const ViewpointStep& st : vr.steps)
    steps.push_back({{"step", st.name},
                     {"viewpoints", st.viewpoints},
                     {"covered_points", st.covered_points},
                     {"poses_evaluated", st.poses_evaluated},
                     {"lines_of_sight", st.lines_of_sight},
                     {"early_stops", st.early_stops},
                     {"capped_picks", st.capped_picks},
                     {"time_ms", st.time_ms}});
  report["viewpoint_steps"] = steps;
  report["unseen"] = {{"occluded", vr.unseen_occluded}, {"gimbal", vr.unseen_gimbal}, {"internal", vr.unseen_internal}};
  report["timings_ms"] = {{"read", rq.read_ms},
                          {"decomposition", plan.decomposition.time_ms},
                          {"map", vr.map_time_ms},
                          {"viewpoints", vr.time_ms},
                          {"planning", nullptr},
                          {"path_total", path_total_ms},
                          {"trajectory", nullptr},
                          {"planning_steps", nullptr},
                          {"eval", rq.evaluate ? json(eval_ms) : json(nullptr)}};
#if FCPLAN_HAVE_PLANNING
  if (plan.planning) {
    const auto& pt = plan.planning->timing;
    report["timings_ms"]["planning"] = pt.total_ms;
    report["timings_ms"]["planning_steps"] = {{"sequence", pt.sequence_ms}, {"path_search", pt.path_search_ms},
                                              {"local", pt.local_ms}, {"refinement", pt.refinement_ms}};
    report["planning"] = {{"path_length_m", plan.planning->path.length_m},
                          {"estimated_time_s", plan.planning->path.estimated_time_s},
                          {"mode", config.planning.mode},
                          {"refine", config.planning.refine}};
    const auto& st = plan.planning->stats;
    report["planning"]["stats"] = {{"subspaces", st.subspaces},
                                   {"pairs", st.pairs},
                                   {"blocked_pairs", st.blocked_pairs},
                                   {"searched_pairs", st.searched_pairs},
                                   {"unreachable_pairs", st.unreachable_pairs},
                                   {"lazy_rounds", st.lazy_rounds},
                                   {"junctions", st.junctions},
                                   {"refine_trials", st.refine_trials},
                                   {"refine_accepted", st.refine_accepted},
                                   {"polish_passes", st.polish_passes},
                                   {"polish_moves", st.polish_moves},
                                   {"length_before_refine_m", st.length_before_refine_m}};
  }
#endif
#if FCPLAN_HAVE_TRAJECTORY
  if (plan.trajectory) {
    report["timings_ms"]["trajectory"] = plan.trajectory->time_ms;
#if FCPLAN_TRAJECTORY_FILES
    report["trajectory"] = io::trajectory_report(*plan.trajectory, config);
#endif
  }
#endif
  report["violations"] = violations;
  report["metrics"] = metrics_json(metrics);
  report["cloud"] = {{"offset_m", vec(offset)}};
  report["stages_missing"] = plan.stages_missing;
  io::write_text_file(dir.path("report.json"), report.dump(1) + "\n");
  io::write_decomposition_json(dir.path("decomposition.json"), sk, plan.decomposition.decomposition);

  if (rq.view) {
    const auto t0 = Clock::now();
    io::ViewData view;
    view.title = report["input"]["name"].get<std::string>();
    view.subtitle = rq.input_name + " \u00b7 " + std::to_string(cloud.points.size()) + " points";
    view.points = cloud.points;
    view.point_subspace = plan.decomposition.decomposition.subspace_of_point;
    view.set_camera(config.camera);
    view.set_skeleton(sk);
    for (const auto& v : plan.viewpoints.viewpoints) view.viewpoints.push_back({v.pose, v.subspace, -1});
    if (plan.path()) view.path = plan.path()->waypoints;
#if FCPLAN_HAVE_TRAJECTORY
    if (plan.trajectory)
      for (const auto& st : plan.trajectory->samples)
        view.trajectory.push_back({st.t_s, {st.position, st.pitch_rad, st.yaw_rad}, st.velocity.norm()});
#endif
    view.report = report_figures(report);
    add_visibility(view, config);
    io::write_view_html(dir.path("view.html"), view);
    spdlog::debug("view.html in {:.0f} ms", ms_since(t0));
  }
  if (!violations.empty()) {
    // A plan that breaks a limit or comes too close to the structure must not replace a good one.
    const std::string good = dir.final_dir().string(), rejected = good + "-rejected";
    dir.commit_as(rejected);
    for (const auto& v : violations) spdlog::error("trajectory check failed: {}", v);
    spdlog::error("the plan breaks the limits above; it was written to {} for inspection, not to {}", rejected, good);
    return 5;
  }
  dir.commit();
  spdlog::info("wrote {}", rq.out_dir.string());

  if (!plan.stages_missing.empty()) {
    std::string missing;
    for (const auto& s : plan.stages_missing) missing += (missing.empty() ? "" : ", ") + s;
    spdlog::error("stage(s) not implemented yet: {}; the folder holds what the existing stages produced", missing);
    return 4;
  }
  return 0;
}

}  // namespace fcplan::app
