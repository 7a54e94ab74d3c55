#include "fcplan/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/camera_models.hpp"
#include "fcplan/core/camera_setup.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan {
namespace {

// Collects problems for one section, prefixing each with "section.field".
class Checker {
 public:
  Checker(std::vector<std::string>& problems, std::string section)
      : problems_(problems), section_(std::move(section)) {}

  void finite(const char* name, double value) {
    if (!std::isfinite(value)) add(name, "must be a finite number", value);
  }
  void positive(const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) add(name, "must be > 0", value);
  }
  void non_negative(const char* name, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) add(name, "must be >= 0", value);
  }
  void in_open(const char* name, double value, double lo, double hi) {
    if (!(value > lo && value < hi)) {
      std::ostringstream s;
      s << "must be in (" << lo << ", " << hi << ")";
      add(name, s.str(), value);
    }
  }
  // (lo, hi]
  void in_half_open(const char* name, double value, double lo, double hi) {
    if (!(value > lo && value <= hi)) {
      std::ostringstream s;
      s << "must be in (" << lo << ", " << hi << "]";
      add(name, s.str(), value);
    }
  }
  void in_closed(const char* name, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "]";
      add(name, s.str(), value);
    }
  }
  void at_least(const char* name, int value, int lo) {
    if (value < lo) add(name, "must be >= " + std::to_string(lo), value);
  }
  void fail(const std::string& message) { problems_.push_back(message); }
  // A value the stage needs: set by the user or derived by plan_scene.
  template <class T>
  void is_set(const char* name, const std::optional<T>& value) {
    if (!value)
      problems_.push_back(section_ + "." + name +
                          " is unset: plan_scene derives it from the cloud; set it to call this stage alone");
  }

 private:
  void add(const char* name, const std::string& rule, double value) {
    std::ostringstream s;
    s << section_ << "." << name << " " << rule << ", got " << value;
    problems_.push_back(s.str());
  }
  std::vector<std::string>& problems_;
  std::string section_;
};

}  // namespace

double CameraConfig::hfov() const {
  if (hfov_deg) return *hfov_deg;
  if (has_datasheet()) return rad2deg(2.0 * std::atan(*sensor_width_mm / (2.0 * *focal_length_mm)));
  return kHfovDeg;
}

double CameraConfig::vfov() const {
  if (vfov_deg) return *vfov_deg;
  if (has_datasheet()) return rad2deg(2.0 * std::atan(*sensor_height_mm / (2.0 * *focal_length_mm)));
  return kVfovDeg;
}

std::optional<double> CameraConfig::pixel_pitch_mm() const {
  if (!has_datasheet()) return std::nullopt;
  return std::max(*sensor_width_mm / *image_width_px, *sensor_height_mm / *image_height_px);
}

std::optional<double> CameraConfig::gsd_mm_per_px(double depth_m) const {
  const auto pitch = pixel_pitch_mm();
  if (!pitch) return std::nullopt;
  return 1000.0 * depth_m * *pitch / *focal_length_mm;
}

void CameraConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "camera");
  const CameraModel* row = model ? find_camera_model(*model) : nullptr;
  if (model && !row) {
    const std::string near = closest_camera_model(*model);
    problems.push_back("camera.model = \"" + *model + "\" is not in the camera table" +
                       (near.empty() ? "" : "; did you mean \"" + near + "\"?") +
                       " (`fcplan config --cameras` lists them; or give the camera's datasheet values)");
  }
  if (sensor_width_mm) c.positive("sensor_width_mm", *sensor_width_mm);
  if (sensor_height_mm) c.positive("sensor_height_mm", *sensor_height_mm);
  if (focal_length_mm) c.positive("focal_length_mm", *focal_length_mm);
  if (image_width_px) c.at_least("image_width_px", *image_width_px, 1);
  if (image_height_px) c.at_least("image_height_px", *image_height_px, 1);
  // Without a model, a datasheet is all five values or none: a field of view from half of one
  // would be a guess.
  const bool any = sensor_width_mm || sensor_height_mm || focal_length_mm || image_width_px || image_height_px;
  if (!model && any && !has_datasheet()) {
    std::string missing;
    const auto need = [&](const char* name, bool set) {
      if (!set) missing += std::string(missing.empty() ? "" : ", ") + "camera." + name;
    };
    need("sensor_width_mm", sensor_width_mm.has_value());
    need("sensor_height_mm", sensor_height_mm.has_value());
    need("focal_length_mm", focal_length_mm.has_value());
    need("image_width_px", image_width_px.has_value());
    need("image_height_px", image_height_px.has_value());
    problems.push_back("the camera's datasheet is incomplete: " + missing +
                       " unset; give all five datasheet values, or camera.model, or none (hfov_deg/vfov_deg alone)");
  }
  if (hfov_deg) c.in_open("hfov_deg", *hfov_deg, 0.0, 180.0);
  if (vfov_deg) c.in_open("vfov_deg", *vfov_deg, 0.0, 180.0);
  if (max_range_m) c.positive("max_range_m", *max_range_m);
  if (pitch_min_deg) c.in_closed("pitch_min_deg", *pitch_min_deg, -90.0, 90.0);
  if (pitch_max_deg) c.in_closed("pitch_max_deg", *pitch_max_deg, -90.0, 90.0);
}

void CaptureConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "capture");
  if (gsd_mm_per_px) c.positive("gsd_mm_per_px", *gsd_mm_per_px);
  c.in_closed("front_overlap", front_overlap, 0.0, 0.95);
  if (interval_s) c.positive("interval_s", *interval_s);
  c.at_least("min_views", min_views, 1);
  if (min_views > kMaxViews) c.fail("capture.min_views must be <= " + std::to_string(kMaxViews) + ", got " + std::to_string(min_views));
  c.in_closed("min_triangulation_deg", min_triangulation_deg, 0.0, 90.0);
  c.non_negative("advanced.min_photo_interval_s", advanced.min_photo_interval_s);
  c.at_least("advanced.footprint_rays", advanced.footprint_rays, 2);
}

double SceneConfig::flight_floor_m() const {
  if (!ground()) return -std::numeric_limits<double>::infinity();
  return ground_z_m.value() + std::max(ground_safe_height_m - 0.5 * map_resolution_m.value(), drone_radius_m);
}

void SceneConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "scene");
  if (start_m && !start_m->allFinite())
    c.fail("scene.start_m must be three finite numbers, got [" + std::to_string(start_m->x()) + ", " +
           std::to_string(start_m->y()) + ", " + std::to_string(start_m->z()) + "]");
  if (ground_z_m) c.finite("ground_z_m", *ground_z_m);
  c.non_negative("ground_safe_height_m", ground_safe_height_m);
  c.positive("drone_radius_m", drone_radius_m);
  if (map_resolution_m) c.positive("map_resolution_m", *map_resolution_m);
}

void LimitsConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "limits");
  c.positive("v_max_mps", v_max_mps);
  c.positive("a_max_mps2", a_max_mps2);
  c.positive("j_max_mps3", j_max_mps3);
  c.positive("yaw_rate_max_radps", yaw_rate_max_radps);
  c.positive("pitch_rate_max_radps", pitch_rate_max_radps);
}

void SkeletonConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "skeleton");
  c.at_least("advanced.thin_points", advanced.thin_points, 10);
  c.at_least("advanced.normal_neighbours", advanced.normal_neighbours, 3);
  c.positive("advanced.rosa_radius_min_cells", advanced.rosa_radius_min_cells);
  c.in_open("advanced.rosa_radius", advanced.rosa_radius, 0.0, 2.0);
  c.positive("advanced.rosa_slab_cells", advanced.rosa_slab_cells);
  c.at_least("advanced.rosa_iterations", advanced.rosa_iterations, 1);
  c.at_least("advanced.smooth_iterations", advanced.smooth_iterations, 0);
  c.at_least("advanced.contract_iterations", advanced.contract_iterations, 0);
  c.in_open("advanced.pivot_radius", advanced.pivot_radius, 0.0, 1.0);
  c.non_negative("prune_length_m", prune_length_m);
  c.in_open("advanced.spur_angle_deg", advanced.spur_angle_deg, 0.0, 90.0);
  c.in_open("branch_turn_deg", branch_turn_deg, 0.0, 180.0);
  c.non_negative("branch_max_length_m", branch_max_length_m);
  c.in_open("advanced.ground_min_share", advanced.ground_min_share, 0.0, 1.0);
  c.non_negative("advanced.oriented_spacing_m", advanced.oriented_spacing_m);
  c.at_least("advanced.allocation_neighbours", advanced.allocation_neighbours, 1);
}

void ViewpointConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "viewpoints");
  if (distance_m) c.positive("distance_m", *distance_m);
  c.non_negative("safe_margin_m", safe_margin_m);
  if (min_clearance_m) c.non_negative("min_clearance_m", *min_clearance_m);
  c.in_half_open("coverage_target", coverage_target, 0.0, 1.0);
  c.at_least("advanced.update_rounds", advanced.update_rounds, 0);
  c.positive("advanced.seed_spacing_m", advanced.seed_spacing_m);
  c.at_least("advanced.min_gain_points", advanced.min_gain_points, 1);
  c.in_closed("advanced.greedy_tolerance", advanced.greedy_tolerance, 0.0, 0.5);
  c.at_least("advanced.max_evaluations_per_pick", advanced.max_evaluations_per_pick, 0);
}

void PlanningConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "planning");
  if (junction_radius_m) c.non_negative("junction_radius_m", *junction_radius_m);
  c.at_least("refine_trials", refine_trials, 0);
  c.at_least("advanced.tsp_iterations", advanced.tsp_iterations, -1);
  c.at_least("advanced.polish_neighbours", advanced.polish_neighbours, 0);
}

void TrajectoryConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "trajectory");
  c.at_least("max_iterations", max_iterations, 0);
  c.positive("sample_dt_s", sample_dt_s);
  c.at_least("advanced.samples_per_piece", advanced.samples_per_piece, 2);
  c.positive("advanced.max_piece_length_m", advanced.max_piece_length_m);
  c.non_negative("advanced.corridor_growth_m", advanced.corridor_growth_m);
  c.non_negative("advanced.corridor_margin_m", advanced.corridor_margin_m);
  c.non_negative("advanced.energy_weight", advanced.energy_weight);
  c.positive("advanced.dynamics_weight", advanced.dynamics_weight);
  c.positive("advanced.corridor_weight", advanced.corridor_weight);
  c.positive("advanced.check_dt_s", advanced.check_dt_s);
  c.in_closed("advanced.limit_tolerance", advanced.limit_tolerance, 0.0, 1.0);
  c.at_least("advanced.repair_rounds", advanced.repair_rounds, 0);
}

void EvalConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "eval");
  if (voxel_m) c.positive("voxel_m", *voxel_m);
  c.positive("every_s", every_s);
  c.positive("clearance_step_m", clearance_step_m);
}

namespace {

// The rules between fields of different sections (or two fields of one), each checked where every
// field it names is set and valid on its own, so that a bad value is reported once.
void check_viewpoint_rules(const CameraConfig& camera, const SceneConfig& scene, const ViewpointConfig& vp,
                           std::vector<std::string>& problems) {
  if (!vp.distance_m || !(*vp.distance_m > 0.0)) return;
  const double d = *vp.distance_m;
  if (vp.min_clearance_m && *vp.min_clearance_m >= d) {
    std::ostringstream m;
    m << "viewpoints.min_clearance_m = " << *vp.min_clearance_m << " is not below viewpoints.distance_m = " << d
      << ": a viewpoint at that distance from the surface can never keep that clearance; lower min_clearance_m or "
         "raise distance_m";
    problems.push_back(m.str());
  }
  // The repair rounds try poses down to the nearest share of D; a D from which even that is out of
  // the camera's range sees nothing.
  const double nearest = vp.advanced.update_rounds > 0 ? kRepairDistanceShares[std::size(kRepairDistanceShares) - 1] : 1.0;
  const double range = camera.range();
  if (range > 0.0 && nearest * d >= range) {
    std::ostringstream m;
    m << "viewpoints.distance_m = " << d << " is too far for camera.max_range_m = " << range
      << ": even the nearest poses tried (" << nearest << " D" << (vp.advanced.update_rounds > 0 ? ", in the repair rounds" : "")
      << ") see none of the surface; lower distance_m or raise max_range_m";
    problems.push_back(m.str());
  }
  if (scene.drone_radius_m > 0.0 && vp.safe_margin_m >= 0.0 && scene.drone_radius_m + vp.safe_margin_m >= d) {
    std::ostringstream m;
    m << "scene.drone_radius_m + viewpoints.safe_margin_m = " << scene.drone_radius_m + vp.safe_margin_m
      << " is not below viewpoints.distance_m = " << d
      << ": every viewpoint would lie within the drone's inflation of the surface; raise distance_m or lower the radius";
    problems.push_back(m.str());
  }
}

void check_camera_rules(const CameraConfig& camera_in, std::vector<std::string>& problems) {
  CameraConfig camera = camera_in;
  resolve_camera(camera);
  if (camera.pitch_min() > camera.pitch_max()) {
    std::ostringstream m;
    m << "camera.pitch_min_deg = " << camera.pitch_min() << " must not exceed camera.pitch_max_deg = " << camera.pitch_max();
    problems.push_back(m.str());
  }
}

// The GSD goal needs the camera's datasheet, and sets the viewpoint distance and the camera's range:
// a distance or range given besides it must be the one it derives (a plan's own config.yaml holds
// all three).
void check_capture_rules(const CameraConfig& camera_in, const CaptureConfig& capture, const ViewpointConfig& vp,
                         std::vector<std::string>& problems) {
  if (!capture.gsd_mm_per_px || !(*capture.gsd_mm_per_px > 0.0)) return;
  CameraConfig camera = camera_in;
  resolve_camera(camera);
  const auto d = gsd_distances(camera, capture);
  if (!d) {
    problems.push_back("capture.gsd_mm_per_px needs the camera's datasheet: set camera.model (`fcplan config --cameras`) "
                       "or camera.sensor_width_mm, sensor_height_mm, focal_length_mm, image_width_px and image_height_px");
    return;
  }
  constexpr double kSame = 1e-3;  // relative: a derived value copied with four decimals is the same
  const auto clash = [&](const char* key, const std::optional<double>& given, double derived) {
    if (!given || std::abs(*given - derived) <= kSame * derived) return;
    std::ostringstream m;
    m << "capture.gsd_mm_per_px = " << *capture.gsd_mm_per_px << " and " << key << " = " << *given
      << " are both set: the GSD sets " << key << " (" << derived << " with this camera); unset one of the two";
    problems.push_back(m.str());
  };
  clash("viewpoints.distance_m", vp.distance_m, d->distance_m);
  clash("camera.max_range_m", camera_in.max_range_m, d->range_m);
}

// A stage works with a resolved camera: a model's values filled in (plan_scene does it).
void require_resolved_camera(const CameraConfig& camera, std::vector<std::string>& problems) {
  if (camera.model && find_camera_model(*camera.model) && !camera.has_datasheet())
    problems.push_back("camera.model = " + *camera.model +
                       " is not resolved into the camera's values: call resolve_camera (plan_scene does) before a stage");
}

// The scene values every stage that flies or sees needs.
void require_scene(const SceneConfig& scene, std::vector<std::string>& problems) {
  Checker c(problems, "scene");
  c.is_set("map_resolution_m", scene.map_resolution_m);
  c.is_set("has_ground", scene.has_ground);
  if (scene.ground()) c.is_set("ground_z_m", scene.ground_z_m);
}

void throw_if_any(std::vector<std::string>& problems) {
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace

ViewpointStageConfig::ViewpointStageConfig(const PlannerConfig& c)
    : camera(c.camera), scene(c.scene), viewpoints(c.viewpoints), eval(c.eval), airspace(c.airspace) {}
PlanningStageConfig::PlanningStageConfig(const PlannerConfig& c)
    : seed(c.seed), scene(c.scene), limits(c.limits), planning(c.planning) {}
TrajectoryStageConfig::TrajectoryStageConfig(const PlannerConfig& c)
    : camera(c.camera), scene(c.scene), limits(c.limits), trajectory(c.trajectory), airspace(c.airspace) {}
EvalStageConfig::EvalStageConfig(const PlannerConfig& c)
    : camera(c.camera), scene(c.scene), eval(c.eval), capture(c.capture) {}
CaptureStageConfig::CaptureStageConfig(const PlannerConfig& c) : camera(c.camera), capture(c.capture) {}

void ViewpointStageConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  scene.validate(problems);
  viewpoints.validate(problems);
  eval.validate(problems);
  check_camera_rules(camera, problems);
  check_viewpoint_rules(camera, scene, viewpoints, problems);
  require_resolved_camera(camera, problems);
  require_scene(scene, problems);
  airspace.validate(problems);
  // The airspace's ceiling is counted from home, and the map reaches from the structure to it.
  if (!airspace.empty()) Checker(problems, "scene").is_set("start_m", scene.start_m);
  Checker v(problems, "viewpoints");
  v.is_set("distance_m", viewpoints.distance_m);
  v.is_set("min_clearance_m", viewpoints.min_clearance_m);
  Checker(problems, "eval").is_set("voxel_m", eval.voxel_m);
  throw_if_any(problems);
}

void PlanningStageConfig::validate() const {
  std::vector<std::string> problems;
  scene.validate(problems);
  limits.validate(problems);
  planning.validate(problems);
  require_scene(scene, problems);
  Checker(problems, "scene").is_set("start_m", scene.start_m);
  Checker(problems, "planning").is_set("junction_radius_m", planning.junction_radius_m);
  throw_if_any(problems);
}

void TrajectoryStageConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  scene.validate(problems);
  limits.validate(problems);
  trajectory.validate(problems);
  airspace.validate(problems);
  check_camera_rules(camera, problems);
  require_resolved_camera(camera, problems);
  require_scene(scene, problems);
  if (airspace.ceiling_m) Checker(problems, "scene").is_set("start_m", scene.start_m);
  throw_if_any(problems);
}

void EvalStageConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  scene.validate(problems);
  eval.validate(problems);
  capture.validate(problems);
  check_camera_rules(camera, problems);
  require_resolved_camera(camera, problems);
  Checker(problems, "eval").is_set("voxel_m", eval.voxel_m);
  throw_if_any(problems);
}

void CaptureStageConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  capture.validate(problems);
  check_camera_rules(camera, problems);
  require_resolved_camera(camera, problems);
  throw_if_any(problems);
}

void MissionConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "mission");
  c.non_negative("flight_budget_s", flight_budget_s);
  c.at_least("drones", drones, 1);
  c.positive("separation_m", separation_m);
  c.non_negative("swap_s", swap_s);
  if (home_m && !home_m->allFinite()) problems.push_back("mission.home_m must be three finite numbers");
  for (const auto& h : homes_m)
    if (!Vec3(h[0], h[1], h[2]).allFinite()) problems.push_back("mission.homes_m must hold finite numbers only");
  if (!homes_m.empty() && static_cast<int>(homes_m.size()) != drones)
    problems.push_back("mission.homes_m has " + std::to_string(homes_m.size()) + " homes for mission.drones = " +
                       std::to_string(drones) + "; give one home per drone, or none (all start at mission.home_m)");
}

void PlannerConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  capture.validate(problems);
  scene.validate(problems);
  limits.validate(problems);
  skeleton.validate(problems);
  viewpoints.validate(problems);
  planning.validate(problems);
  trajectory.validate(problems);
  eval.validate(problems);
  airspace.validate(problems);
  mission.validate(problems);
  check_camera_rules(camera, problems);
  check_capture_rules(camera, capture, viewpoints, problems);
  // The viewpoint rules on the distance and range the run will use (a GSD derives both).
  CameraConfig effective_camera = camera;
  resolve_camera(effective_camera);
  ViewpointConfig effective_viewpoints = viewpoints;
  if (const auto d = gsd_distances(effective_camera, capture)) {
    if (!effective_camera.max_range_m) effective_camera.max_range_m = d->range_m;
    if (!effective_viewpoints.distance_m) effective_viewpoints.distance_m = d->distance_m;
  }
  check_viewpoint_rules(effective_camera, scene, effective_viewpoints, problems);
  throw_if_any(problems);
}

}  // namespace fcplan
