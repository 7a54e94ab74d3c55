#include "fcplan/pipeline/plan_scene.hpp"

#include <chrono>
#include <iomanip>
#include <sstream>

#include "fcplan/core/camera_setup.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/core/units.hpp"
#include "fcplan/geometry/point_spacing.hpp"

namespace fcplan {
namespace {

// A start far from the structure is a start in another frame (the local one, say, for a UTM
// cloud): its first leg would be searched over a grid kilometres wide, for minutes. `field` names
// the position (scene.start_m, or a sortie's home).
void check_start_near(const ScenePlan& s, const Vec3& start, const std::string& field) {
  const Vec3 outside = (s.bounds.min - start).cwiseMax(start - s.bounds.max).cwiseMax(Vec3::Zero());
  const double far = std::max(2000.0, 20.0 * s.bounds.extent().maxCoeff());
  if (outside.norm() <= far) return;
  std::ostringstream m;
  const Vec3 in = s.frame.to_input(start), lo = s.frame.to_input(s.bounds.min), hi = s.frame.to_input(s.bounds.max);
  m << std::fixed << std::setprecision(1) << field << " = [" << in.x() << ", " << in.y() << ", " << in.z()
    << "] is " << outside.norm() / 1000.0 << " km from the structure (bounds [" << lo.x() << ", " << lo.y() << ", "
    << lo.z() << "] .. [" << hi.x() << ", " << hi.y() << ", " << hi.z()
    << "]); set " << field << " to the take-off point, in the cloud's own frame";
  throw ConfigError({m.str()});
}

// A start in forbidden space could never take off: refused before any work, naming the limit.
void check_start_airspace(const ScenePlan& s, const Vec3& start, const std::string& field) {
  const PlannerConfig& c = s.local_config;
  if (c.airspace.empty()) return;
  std::string limit;
  const double margin = airspace_margin_m(c.airspace, start, c.scene.start_m->z(), &limit);
  if (margin >= c.scene.drone_radius_m) return;
  const Vec3 in = s.frame.to_input(start);
  std::ostringstream m;
  m << std::fixed << std::setprecision(2) << field << " = [" << in.x() << ", " << in.y() << ", " << in.z() << "] ";
  if (margin >= 0.0)
    m << "is " << margin << " m from " << limit << ", closer than scene.drone_radius_m = " << c.scene.drone_radius_m;
  else if (limit == "airspace.fence_m")
    m << "lies outside " << limit << " (" << -margin << " m)";
  else
    m << "lies inside " << limit << " (" << -margin << " m deep)";
  m << "; move the start (the take-off point) into the allowed airspace, or change the limit";
  throw ConfigError({m.str()});
}

// The take-off points: scene.start_m, and with sorties each drone's home (mission.home_m, homes_m).
std::vector<std::pair<Vec3, std::string>> take_off_points(const PlannerConfig& c) {
  std::vector<std::pair<Vec3, std::string>> out;
  if (c.scene.start_m) out.emplace_back(*c.scene.start_m, "scene.start_m");
  if (!c.mission.split()) return out;
  if (c.mission.home_m) out.emplace_back(*c.mission.home_m, "mission.home_m");
  for (std::size_t k = 0; k < c.mission.homes_m.size(); ++k)
    out.emplace_back(Vec3(c.mission.homes_m[k][0], c.mission.homes_m[k][1], c.mission.homes_m[k][2]),
                     "mission.homes_m[" + std::to_string(k) + "]");
  return out;
}

std::vector<Vec3> shifted(const std::vector<Vec3>& pts, const Vec3& offset) {
  std::vector<Vec3> out(pts);
  for (Vec3& p : out) p += offset;
  return out;
}

}  // namespace

std::vector<TimedPose> trajectory_poses(const Plan& plan) {
  std::vector<TimedPose> out;
  if (plan.sorties) {  // the sorties flown back to back: the metric's time and length are their sums
    double t0 = 0.0;
    for (const Sortie& s : plan.sorties->sorties) {
      for (const auto& st : s.trajectory.samples) out.push_back({t0 + st.t_s, {st.position, st.pitch_rad, st.yaw_rad}});
      t0 += s.duration_s();
    }
    return out;
  }
  if (plan.trajectory)
    for (const auto& st : plan.trajectory->samples) out.push_back({st.t_s, {st.position, st.pitch_rad, st.yaw_rad}});
  return out;
}

std::vector<TimedPose> photo_poses(const Plan& plan) {
  std::vector<TimedPose> out;
  if (plan.sorties) {
    double t0 = 0.0;
    for (const Sortie& s : plan.sorties->sorties) {
      if (s.photos)
        for (const Photo& p : s.photos->photos) out.push_back({t0 + p.t_s, p.pose});
      t0 += s.duration_s();
    }
    return out;
  }
  if (plan.photos)
    for (const Photo& p : plan.photos->photos) out.push_back({p.t_s, p.pose});
  return out;
}

std::vector<Pose> viewpoint_poses(const Plan& plan) {
  std::vector<Pose> out;
  for (const auto& v : plan.viewpoints.viewpoints) out.push_back(v.pose);
  return out;
}

ScenePlan plan_scene(const SurfaceCloud& cloud, const PlannerConfig& config, const SceneOptions& options) {
  config.validate();
  if (cloud.points.empty()) throw PlanningError("the cloud has no points");
  ScenePlan s;
  s.frame.offset_m = cloud.offset_m;
  s.bounds = bounds_of(cloud.points);
  if (const auto problem = units_problem(s.bounds)) throw InputError(*problem);
  s.spacing_m = median_spacing(cloud.points, 20000);
  s.local_config = s.frame.to_local(config);
  CameraSetup camera = resolve_capture(s.local_config);
  s.derived = std::move(camera.derived);
  s.camera_overrides = std::move(camera.overrides);
  for (DerivedValue& d : fit_defaults_to_scene(s.local_config, s.bounds, s.spacing_m, s.frame)) s.derived.push_back(std::move(d));
  s.local_config.validate();  // the derived values against the ones the user set
  for (const auto& [p, field] : take_off_points(s.local_config)) {
    check_start_near(s, p, field);
    check_start_airspace(s, p, field);
  }
  // What the run used, in the input frame: `fcplan plan CLOUD -c <plan>/config.yaml` plans the same.
  s.config = s.frame.to_input(s.local_config);
  if (options.on_setup) options.on_setup(s);

  s.plan = run_pipeline(cloud, s.local_config, {options.trajectory, options.on_stage, s.frame.offset_m});

  if (options.evaluate) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Vec3> eval_points;
    if (options.eval_cloud) eval_points = shifted(options.eval_cloud->points, options.eval_cloud->offset_m - cloud.offset_m);
    const std::vector<Vec3>& pts = options.eval_cloud ? eval_points : cloud.points;
    s.eval_points = pts.size();
    s.metrics = eval::evaluate(pts, trajectory_poses(s.plan), viewpoint_poses(s.plan), EvalStageConfig(s.local_config));
    if (s.plan.photos) s.capture = eval::capture_metrics(pts, photo_poses(s.plan), EvalStageConfig(s.local_config));
    s.unseen = classify_unseen(pts, viewpoint_poses(s.plan), cloud.points, s.plan.viewpoints.map, s.local_config);
    s.eval_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  const ViewpointResult& vr = s.plan.viewpoints;
  const double stage_pct = vr.total_points ? 100.0 * static_cast<double>(vr.covered_points) / static_cast<double>(vr.total_points) : 0.0;
  const double coverage_pct = s.metrics && s.metrics->viewpoint_coverage ? *s.metrics->viewpoint_coverage : stage_pct;
  s.shortfall = coverage_shortfall(coverage_pct, vr, s.unseen ? &*s.unseen : nullptr, s.config, s.bounds.extent().maxCoeff());
  return s;
}

namespace {

// The config of a metric run on `cloud`: in its local frame, the camera resolved, the unset
// evaluation values derived from the cloud.
PlannerConfig local_eval_config(const SurfaceCloud& cloud, const LocalFrame& frame, const PlannerConfig& config) {
  PlannerConfig local = frame.to_local(config);
  resolve_capture(local);
  fit_eval_to_scene(local.eval, bounds_of(cloud.points));
  return local;
}

std::vector<TimedPose> to_local(const LocalFrame& frame, std::vector<TimedPose> poses) {
  for (auto& t : poses) t.pose = frame.to_local(t.pose);
  return poses;
}

}  // namespace

eval::Metrics evaluate_scene(const SurfaceCloud& cloud, const std::vector<TimedPose>& trajectory,
                             const std::vector<Pose>& viewpoints, const PlannerConfig& config) {
  const LocalFrame frame{cloud.offset_m};
  const PlannerConfig local = local_eval_config(cloud, frame, config);
  std::vector<Pose> vps;
  for (const Pose& p : viewpoints) vps.push_back(frame.to_local(p));
  return eval::evaluate(cloud.points, to_local(frame, trajectory), vps, EvalStageConfig(local));
}

eval::CaptureMetrics evaluate_photos(const SurfaceCloud& cloud, const std::vector<TimedPose>& photos,
                                     const PlannerConfig& config) {
  const LocalFrame frame{cloud.offset_m};
  const PlannerConfig local = local_eval_config(cloud, frame, config);
  return eval::capture_metrics(cloud.points, to_local(frame, photos), EvalStageConfig(local));
}

}  // namespace fcplan
