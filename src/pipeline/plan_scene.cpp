#include "fcplan/pipeline/plan_scene.hpp"

#include <chrono>
#include <iomanip>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/point_spacing.hpp"

namespace fcplan {
namespace {

// A start far from the structure is a start in another frame (the local one, say, for a UTM
// cloud): its first leg would be searched over a grid kilometres wide, for minutes.
void check_start_near(const ScenePlan& s) {
  const Vec3 start = *s.local_config.scene.start_m;
  const Vec3 outside = (s.bounds.min - start).cwiseMax(start - s.bounds.max).cwiseMax(Vec3::Zero());
  const double far = std::max(2000.0, 20.0 * s.bounds.extent().maxCoeff());
  if (outside.norm() <= far) return;
  std::ostringstream m;
  const Vec3 in = s.frame.to_input(start), lo = s.frame.to_input(s.bounds.min), hi = s.frame.to_input(s.bounds.max);
  m << std::fixed << std::setprecision(1) << "scene.start_m = [" << in.x() << ", " << in.y() << ", " << in.z()
    << "] is " << outside.norm() / 1000.0 << " km from the structure (bounds [" << lo.x() << ", " << lo.y() << ", "
    << lo.z() << "] .. [" << hi.x() << ", " << hi.y() << ", " << hi.z()
    << "]); set scene.start_m to the take-off point, in the cloud's own frame";
  throw ConfigError({m.str()});
}

// A start in forbidden space could never take off: refused before any work, naming the limit.
void check_start_airspace(const ScenePlan& s) {
  const PlannerConfig& c = s.local_config;
  if (c.airspace.empty()) return;
  const Vec3 start = *c.scene.start_m;
  std::string limit;
  const double margin = airspace_margin_m(c.airspace, start, start.z(), &limit);
  if (margin >= c.scene.drone_radius_m) return;
  const Vec3 in = s.frame.to_input(start);
  std::ostringstream m;
  m << std::fixed << std::setprecision(2) << "scene.start_m = [" << in.x() << ", " << in.y() << ", " << in.z() << "] ";
  if (margin >= 0.0)
    m << "is " << margin << " m from " << limit << ", closer than scene.drone_radius_m = " << c.scene.drone_radius_m;
  else if (limit == "airspace.fence_m")
    m << "lies outside " << limit << " (" << -margin << " m)";
  else
    m << "lies inside " << limit << " (" << -margin << " m deep)";
  m << "; move the start (the take-off point) into the allowed airspace, or change the limit";
  throw ConfigError({m.str()});
}

std::vector<Vec3> shifted(const std::vector<Vec3>& pts, const Vec3& offset) {
  std::vector<Vec3> out(pts);
  for (Vec3& p : out) p += offset;
  return out;
}

}  // namespace

std::vector<TimedPose> trajectory_poses(const Plan& plan) {
  std::vector<TimedPose> out;
  if (plan.trajectory)
    for (const auto& st : plan.trajectory->samples) out.push_back({st.t_s, {st.position, st.pitch_rad, st.yaw_rad}});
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
  s.spacing_m = median_spacing(cloud.points, 20000);
  s.local_config = s.frame.to_local(config);
  s.derived = fit_defaults_to_scene(s.local_config, s.bounds, s.spacing_m, s.frame);
  s.local_config.validate();  // the derived values against the ones the user set
  if (s.local_config.scene.start_m) check_start_near(s);
  check_start_airspace(s);
  // What the run used, in the input frame: `fcplan plan CLOUD -c <plan>/config.yaml` plans the same.
  s.config = s.frame.to_input(s.local_config);
  if (options.on_setup) options.on_setup(s);

  s.plan = run_pipeline(cloud, s.local_config, {options.trajectory, options.on_stage});

  if (options.evaluate) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Vec3> eval_points;
    if (options.eval_cloud) eval_points = shifted(options.eval_cloud->points, options.eval_cloud->offset_m - cloud.offset_m);
    const std::vector<Vec3>& pts = options.eval_cloud ? eval_points : cloud.points;
    s.eval_points = pts.size();
    s.metrics = eval::evaluate(pts, trajectory_poses(s.plan), viewpoint_poses(s.plan), EvalStageConfig(s.local_config));
    s.eval_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  return s;
}

eval::Metrics evaluate_scene(const SurfaceCloud& cloud, const std::vector<TimedPose>& trajectory,
                             const std::vector<Pose>& viewpoints, const PlannerConfig& config) {
  const LocalFrame frame{cloud.offset_m};
  PlannerConfig local = frame.to_local(config);
  fit_eval_to_scene(local.eval, bounds_of(cloud.points));
  std::vector<TimedPose> traj(trajectory);
  for (auto& t : traj) t.pose = frame.to_local(t.pose);
  std::vector<Pose> vps;
  for (const Pose& p : viewpoints) vps.push_back(frame.to_local(p));
  return eval::evaluate(cloud.points, traj, vps, EvalStageConfig(local));
}

}  // namespace fcplan
