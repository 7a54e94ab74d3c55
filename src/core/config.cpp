#include "fcplan/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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

void CameraConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "camera");
  c.in_open("hfov_deg", hfov_deg, 0.0, 180.0);
  c.in_open("vfov_deg", vfov_deg, 0.0, 180.0);
  c.positive("max_range_m", max_range_m);
  c.in_closed("pitch_min_deg", pitch_min_deg, -90.0, 90.0);
  c.in_closed("pitch_max_deg", pitch_max_deg, -90.0, 90.0);
  if (pitch_min_deg > pitch_max_deg)
    c.fail("camera.pitch_min_deg must not exceed camera.pitch_max_deg");
}

double SceneConfig::flight_floor_m() const {
  if (!has_ground) return -std::numeric_limits<double>::infinity();
  return ground_z_m + std::max(ground_safe_height_m - 0.5 * map_resolution_m, drone_radius_m);
}

void SceneConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "scene");
  for (int i = 0; i < 3; ++i) c.finite("start_m", start_m[i]);
  c.finite("ground_z_m", ground_z_m);
  c.non_negative("ground_safe_height_m", ground_safe_height_m);
  c.positive("drone_radius_m", drone_radius_m);
  c.positive("map_resolution_m", map_resolution_m);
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
  c.at_least("thin_points", thin_points, 10);
  c.at_least("normal_neighbours", normal_neighbours, 3);
  c.positive("rosa_radius_min_cells", rosa_radius_min_cells);
  c.in_open("rosa_radius", rosa_radius, 0.0, 2.0);
  c.positive("rosa_slab_cells", rosa_slab_cells);
  c.at_least("rosa_iterations", rosa_iterations, 1);
  c.at_least("smooth_iterations", smooth_iterations, 0);
  c.at_least("contract_iterations", contract_iterations, 0);
  c.in_open("pivot_radius", pivot_radius, 0.0, 1.0);
  c.non_negative("prune_length_m", prune_length_m);
  c.in_open("spur_angle_deg", spur_angle_deg, 0.0, 90.0);
  c.in_open("branch_turn_deg", branch_turn_deg, 0.0, 180.0);
  c.non_negative("branch_max_length_m", branch_max_length_m);
  c.in_open("ground_min_share", ground_min_share, 0.0, 1.0);
  c.non_negative("oriented_spacing_m", oriented_spacing_m);
  c.at_least("allocation_neighbours", allocation_neighbours, 1);
}

void ViewpointConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "viewpoints");
  c.positive("distance_m", distance_m);
  c.non_negative("safe_margin_m", safe_margin_m);
  c.non_negative("min_clearance_m", min_clearance_m);
  c.at_least("update_rounds", update_rounds, 0);
  c.positive("seed_spacing_m", seed_spacing_m);
  c.at_least("min_gain_points", min_gain_points, 1);
  if (min_clearance_m >= distance_m && distance_m > 0.0) {
    std::ostringstream m;
    m << "viewpoints.min_clearance_m = " << min_clearance_m << " is not below viewpoints.distance_m = " << distance_m
      << ": a viewpoint at that distance from the surface can never keep that clearance; lower min_clearance_m or "
         "raise distance_m";
    c.fail(m.str());
  }
  c.positive("coverage_target", coverage_target);
  c.in_closed("coverage_target", coverage_target, 0.0, 1.0);
  c.in_closed("greedy_tolerance", greedy_tolerance, 0.0, 0.5);
  c.at_least("max_evaluations_per_pick", max_evaluations_per_pick, 0);
  if (method != "greedy" && method != "paper")
    c.fail("viewpoints.method must be \"greedy\" or \"paper\", got \"" + method + "\"");
}

void PlanningConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "planning");
  if (mode != "hierarchical" && mode != "global")
    c.fail("planning.mode must be \"hierarchical\" or \"global\", got \"" + mode + "\"");
  c.non_negative("junction_radius_m", junction_radius_m);
  c.at_least("refine_trials", refine_trials, 0);
  c.at_least("tsp_iterations", tsp_iterations, -1);
  c.at_least("polish_neighbours", polish_neighbours, 0);
}

void TrajectoryConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "trajectory");
  c.at_least("max_iterations", max_iterations, 0);
  c.positive("sample_dt_s", sample_dt_s);
  c.at_least("samples_per_piece", samples_per_piece, 2);
  c.positive("max_piece_length_m", max_piece_length_m);
  c.non_negative("corridor_growth_m", corridor_growth_m);
  c.non_negative("corridor_margin_m", corridor_margin_m);
  c.non_negative("energy_weight", energy_weight);
  c.positive("dynamics_weight", dynamics_weight);
  c.positive("corridor_weight", corridor_weight);
  c.positive("check_dt_s", check_dt_s);
  c.in_closed("limit_tolerance", limit_tolerance, 0.0, 1.0);
  c.at_least("repair_rounds", repair_rounds, 0);
}

void EvalConfig::validate(std::vector<std::string>& problems) const {
  Checker c(problems, "eval");
  c.positive("voxel_m", voxel_m);
  c.positive("every_s", every_s);
  c.positive("clearance_step_m", clearance_step_m);
}

void PlannerConfig::validate() const {
  std::vector<std::string> problems;
  camera.validate(problems);
  scene.validate(problems);
  limits.validate(problems);
  skeleton.validate(problems);
  viewpoints.validate(problems);
  planning.validate(problems);
  trajectory.validate(problems);
  eval.validate(problems);
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace fcplan
