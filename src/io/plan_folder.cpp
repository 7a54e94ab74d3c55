#include "fcplan/io/plan_folder.hpp"

#include <algorithm>
#include <cmath>

#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/io/decomposition_file.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/plan_view.hpp"
#include "fcplan/io/sortie_files.hpp"
#include "fcplan/io/trajectory_files.hpp"
#include "fcplan/io/view_html.hpp"

namespace fcplan::io {
namespace {

using nlohmann::json;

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

std::vector<Rgb> colours_of(const std::vector<int>& ids) {
  std::vector<Rgb> c(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) c[i] = palette(ids[i]);
  return c;
}

std::vector<Vec3> to_input(const std::vector<Vec3>& pts, const LocalFrame& frame) {
  std::vector<Vec3> out(pts);
  for (Vec3& p : out) p = frame.to_input(p);
  return out;
}

json planning_json(const PlanningResult& pr, const PlanningConfig& config) {
  const auto& st = pr.stats;
  return {{"path_length_m", pr.path.length_m},
          {"estimated_time_s", pr.path.estimated_time_s},
          {"mode", std::string(enum_name(config.mode))},
          {"refine", config.refine},
          {"stats",
           {{"subspaces", st.subspaces},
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
            {"length_before_refine_m", st.length_before_refine_m}}}};
}

}  // namespace

std::vector<std::string> plan_violations(const Plan& plan) {
  std::vector<std::string> out = plan.trajectory ? plan.trajectory->violations : std::vector<std::string>{};
  if (plan.sorties && plan.sorties->sorties.size() > 1)
    for (std::size_t i = 0; i < plan.sorties->sorties.size(); ++i)
      for (const std::string& v : plan.sorties->sorties[i].trajectory.violations)
        out.push_back("sorties/" + sortie_dir_name(static_cast<int>(i) + 1) + ": " + v);
  return out;
}

json capture_metrics_json(const eval::CaptureMetrics& m) {
  json c = {{"photos", m.photos},
            {"points_evaluated", m.points_evaluated},  // fewer than the cloud's past eval::kMaxCapturePoints
            {"photos_per_s", m.duration_s > 0.0 ? json(static_cast<double>(m.photos) / m.duration_s) : json(nullptr)},
            {"max_photos_in_1_s", m.max_photos_per_s},
            {"seen_from_at_least_percent", {{"1", m.seen_1}, {"2", m.seen_2}, {"3", m.seen_3}}},
            {"min_views", m.min_views},
            {"min_triangulation_deg", m.min_triangulation_deg},
            {"covered_percent", m.covered},
            {"median_spread_deg", opt(m.median_spread_deg)},
            {"median_incidence_deg", opt(m.median_incidence_deg)},
            {"incidence_over_60_percent", opt(m.incidence_over_60)},
            {"gsd_mm_per_px", nullptr}};
  if (m.gsd)
    c["gsd_mm_per_px"] = {{"median", m.gsd->median}, {"p95", m.gsd->p95}, {"max", m.gsd->max},
                          {"target", opt(m.gsd->target)}, {"worse_than_target_percent", opt(m.gsd->worse_than_target)}};
  return c;
}

namespace {

// report.json "capture": the schedule's counts and the photos' figures on the evaluation cloud.
json capture_json(const Plan& plan, const std::optional<eval::CaptureMetrics>& metrics) {
  if (!plan.photos) return nullptr;
  const PhotoSchedule& ps = *plan.photos;
  json c = metrics ? capture_metrics_json(*metrics) : json::object();
  c.update({{"photos", ps.photos.size()}, {"at_viewpoints", ps.at_viewpoints}, {"between_viewpoints", ps.between}, {"for_min_views", ps.for_views},
            {"short_overlaps", ps.short_overlaps}, {"min_overlap", ps.min_overlap}});
  return c;
}

json viewpoint_steps_json(const ViewpointResult& vr) {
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
  return steps;
}

// The airspace's figures: its limits, the flight's nearest approach, and the points of the structure
// that only forbidden poses see (their share of the cloud, and their indices for the viewer).
json airspace_report(const ScenePlan& s) {
  const Airspace& a = s.config.airspace;
  const ViewpointResult& vr = s.plan.viewpoints;
  const double total = static_cast<double>(std::max<std::uint64_t>(1, vr.total_points));
  json out = {{"keep_out_boxes", a.keep_out_boxes_m.size()},
              {"keep_out_prisms", a.keep_out_prisms.size()},
              {"fence", !a.fence_m.empty()},
              {"ceiling_m", a.ceiling_m ? json(*a.ceiling_m) : json(nullptr)},
              {"min_airspace_margin_m", nullptr},
              {"seen_only_from_forbidden_percent", 100.0 * static_cast<double>(vr.airspace_only_points.size()) / total},
              {"seen_only_from_forbidden_points", vr.airspace_only_points.size()},
              {"seen_only_from_forbidden_units", vr.unseen_airspace},
              {"seen_only_from_forbidden_point_indices", vr.airspace_only_points}};
  if (s.plan.trajectory && std::isfinite(s.plan.trajectory->checks.min_airspace_margin_m))
    out["min_airspace_margin_m"] = s.plan.trajectory->checks.min_airspace_margin_m;
  return out;
}

// Why the evaluation points no viewpoint sees are unseen (pipeline/unseen_reasons.hpp), and the
// viewpoint stage's own account by surface unit (map voxels) beside it.
json unseen_json(const ScenePlan& s) {
  const ViewpointResult& vr = s.plan.viewpoints;
  json out = {{"basis", s.unseen ? "evaluation points" : "not evaluated"}};
  if (s.unseen) {
    out["total"] = s.unseen->unseen();
    for (int r = 0; r < kUnseenCauses; ++r) out[unseen_cause_name(static_cast<UnseenCause>(r))] = s.unseen->count[r];
  }
  out["units"] = {{"occluded", vr.unseen_occluded}, {"gimbal", vr.unseen_gimbal}, {"internal", vr.unseen_internal},
                  {"airspace", vr.unseen_airspace}};
  return out;
}

}  // namespace

json plan_report(const ScenePlan& s, std::size_t points, const PlanSource& source) {
  const Plan& plan = s.plan;
  const Vec3 offset = s.frame.offset_m;
  json report;
  report["schema_version"] = 1;
  report["fcplan_version"] = FCPLAN_VERSION;
  report["seed"] = s.config.seed;
  report["input"] = {{"path", source.path},
                     {"cloud", source.from_file ? std::filesystem::absolute(source.path).string() : std::string()},
                     {"name", source.name.empty() ? std::filesystem::path(source.path).stem().string() : source.name},
                     {"format", source.format}, {"encoding", source.encoding},
                     {"points", points}, {"dropped", source.dropped}, {"offset_m", vec(offset)},
                     {"bounds_min", vec(s.frame.to_input(s.bounds.min))},
                     {"bounds_max", vec(s.frame.to_input(s.bounds.max))}, {"spacing_m", s.spacing_m},
                     {"warnings", source.warnings}};
  report["eval_cloud"] = {{"path", source.eval_path.empty() ? source.path : source.eval_path},
                          {"points", s.metrics ? s.eval_points : points}};
  report["parameters"] = config_json(s.config);
  json derived = json::array();
  for (const DerivedValue& d : s.derived) derived.push_back(d.text());
  report["derived_parameters"] = derived;
  report["camera_overrides"] = s.camera_overrides;
  const Skeleton& sk = plan.decomposition.skeleton;
  const auto& vr = plan.viewpoints;
  report["counts"] = {{"points", points},
                      {"subspaces", plan.decomposition.decomposition.subspace_count},
                      {"skeleton_vertices", sk.vertices.size()},
                      {"joints", sk.joints.size()},
                      {"viewpoints", vr.viewpoints.size()},
                      {"enclosed_voxels", vr.enclosed_voxels},
                      {"viewpoints_per_subspace", vr.count_per_subspace},
                      {"waypoints", plan.path().waypoints.size()}};
  report["viewpoint_steps"] = viewpoint_steps_json(vr);
  report["unseen"] = unseen_json(s);
  report["coverable_coverage"] = s.unseen ? json(s.unseen->coverable_coverage()) : json(nullptr);
  if (!s.config.airspace.empty()) report["airspace"] = airspace_report(s);
  if (const auto& f = s.shortfall) {
    json shares = json::object();
    for (int c = 0; c < kUnseenCauses; ++c) shares[unseen_cause_name(static_cast<UnseenCause>(c))] = f->share[c];
    report["coverage_shortfall"] = {{"coverage_pct", f->coverage_pct}, {"target_pct", f->target_pct},
                                    {"basis", f->basis},          {"unseen_shares", shares},
                                    {"fixes", f->fixes},          {"message", f->text()}};
  } else
    report["coverage_shortfall"] = nullptr;
  const auto& pt = plan.planning.timing;
  report["timings_ms"] = {{"read", source.read_ms},
                          {"decomposition", plan.decomposition.time_ms},
                          {"map", vr.map_time_ms},
                          {"viewpoints", vr.time_ms},
                          {"planning", pt.total_ms},
                          {"path_total", source.read_ms + plan.path_total_ms},
                          {"trajectory", plan.trajectory ? json(plan.trajectory->time_ms) : json(nullptr)},
                          {"photos", plan.photos ? json(plan.photos->time_ms) : json(nullptr)},
                          {"planning_steps",
                           {{"sequence", pt.sequence_ms}, {"path_search", pt.path_search_ms},
                            {"local", pt.local_ms}, {"refinement", pt.refinement_ms}}},
                          {"eval", s.metrics ? json(s.eval_ms) : json(nullptr)},
                          {"unseen_reasons", s.unseen ? json(s.unseen->time_ms) : json(nullptr)}};
  report["planning"] = planning_json(plan.planning, s.config.planning);
  if (plan.trajectory) report["trajectory"] = trajectory_report(*plan.trajectory, s.local_config);
  report["violations"] = plan_violations(plan);
  if (plan.sorties) {
    json sj = sorties_json(*plan.sorties, s.config, s.frame);
    sj.erase("sorties");
    sj["count"] = plan.sorties->sorties.size();
    sj["time_ms"] = plan.sorties->time_ms;
    sj["single_flight_ms"] = plan.sorties->single_flight_ms;
    sj["model_ms"] = plan.sorties->model_ms;
    report["sorties"] = sj;
  }
  report["metrics"] = metrics_json(s.metrics.value_or(eval::Metrics{}));
  report["capture"] = capture_json(plan, s.capture);
  report["cloud"] = {{"offset_m", vec(offset)}};
  return report;
}

namespace {

// The viewer's samples of a trajectory, `shift_s` later (a sortie's take-off on the mission's timeline).
std::vector<ViewData::Sample> view_samples(const TrajectoryResult& t, double shift_s) {
  std::vector<ViewData::Sample> out;
  out.reserve(t.samples.size());
  for (const auto& st : t.samples)
    out.push_back({st.t_s + shift_s, {st.position, st.pitch_rad, st.yaw_rad}, st.velocity.norm()});
  return out;
}

}  // namespace

PlanFolderResult write_plan_folder(const std::filesystem::path& out_dir, const SurfaceCloud& cloud,
                                   const ScenePlan& s, const PlanSource& source, const PlanFolderOptions& options) {
  const Plan& plan = s.plan;
  const LocalFrame& frame = s.frame;
  StagedDir dir(out_dir, options.inputs);
  std::vector<ViewpointRow> vrows;
  for (const auto& v : plan.viewpoints.viewpoints) vrows.push_back({frame.to_input(v.pose), v.subspace});
  write_viewpoints_csv(dir.path("viewpoints.csv").string(), vrows);
  write_flight_files(dir.tmp_dir(), plan.path(), plan.trajectory ? &*plan.trajectory : nullptr,
                     plan.photos ? &*plan.photos : nullptr, frame);
  if (plan.sorties) write_sorties(dir.tmp_dir(), *plan.sorties, s.config, frame);
  const Skeleton& sk = plan.decomposition.skeleton;
  std::vector<int> vertex_branch(sk.vertices.size(), 0);
  for (std::size_t b = 0; b < sk.branches.size(); ++b)
    for (int v : sk.branches[b]) vertex_branch[v] = static_cast<int>(b);
  write_ply_lines(dir.path("skeleton.ply").string(), to_input(sk.vertices, frame), sk.edges, colours_of(vertex_branch));
  write_ply_points(dir.path("subspaces.ply").string(), to_input(cloud.points, frame),
                   colours_of(plan.decomposition.decomposition.subspace_of_point));
  write_text_file(dir.path("config.yaml"), to_yaml(s.config));
  const json report = plan_report(s, cloud.points.size(), source);
  write_text_file(dir.path("report.json"), report.dump(1) + "\n");
  write_decomposition_json(dir.path("decomposition.json"), sk, plan.decomposition.decomposition);
  // The unseen points' reasons, when the evaluation cloud is the planned one (the view colours them).
  const bool reasons_on_cloud = s.unseen && source.eval_path.empty() && s.unseen->reason.size() == cloud.points.size();
  if (reasons_on_cloud) {
    std::vector<UnseenRow> rows;
    for (std::size_t i = 0; i < cloud.points.size(); ++i)
      if (s.unseen->reason[i] != UnseenReasons::kSeen)
        rows.push_back({static_cast<std::uint32_t>(i), frame.to_input(cloud.points[i]), s.unseen->reason[i]});
    write_unseen_csv(dir.path("unseen.csv").string(), rows);
  }

  if (options.view) {
    ViewData view;
    view.title = report["input"]["name"].get<std::string>();
    view.subtitle = source.path + " \u00b7 " + std::to_string(cloud.points.size()) + " points";
    view.points = cloud.points;
    view.point_subspace = plan.decomposition.decomposition.subspace_of_point;
    view.set_camera(s.config.camera);
    view.set_skeleton(sk);
    for (const auto& v : plan.viewpoints.viewpoints) view.viewpoints.push_back({v.pose, v.subspace, -1});
    view.path = plan.path().waypoints;
    if (plan.trajectory) view.trajectory = view_samples(*plan.trajectory, 0.0);
    if (plan.photos)
      for (const Photo& p : plan.photos->photos) view.photos.push_back({p.t_s, p.pose});
    if (plan.sorties && !plan.trajectory) {  // several sorties, on the mission's timeline
      for (std::size_t i = 0; i < plan.sorties->sorties.size(); ++i) {
        const Sortie& so = plan.sorties->sorties[i];
        view.sorties.push_back({static_cast<int>(i) + 1, so.drone + 1, so.start_s, so.duration_s(),
                                view_samples(so.trajectory, so.start_s)});
        if (so.photos)
          for (const Photo& p : so.photos->photos) view.photos.push_back({p.t_s + so.start_s, p.pose});
      }
      std::stable_sort(view.photos.begin(), view.photos.end(),
                       [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
    }
    view.report = report_figures(report);
    view.set_airspace(s.local_config.airspace, s.local_config.scene.start_m->z(), report);
    if (reasons_on_cloud) view.unseen_reason = s.unseen->reason;
    add_visibility(view, s.local_config);
    write_view_html(dir.path("view.html"), view);
  }
  PlanFolderResult out;
  out.final_dir = dir.final_dir();
  out.violations = plan_violations(plan);
  out.rejected = !out.violations.empty();
  if (out.rejected) {
    out.dir = dir.final_dir().string() + "-rejected";
    dir.commit_as(out.dir);
  } else {
    out.dir = dir.final_dir();
    dir.commit();
  }
  return out;
}

}  // namespace fcplan::io
