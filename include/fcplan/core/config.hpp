// Configuration: one struct per stage, each with a default for every field and the unit in its
// name. `visit` lists the fields by their YAML key so that the config file reader, `--set key=value`,
// `validate()` messages and the report's "parameters used" all share one list.
// A field whose value depends on the scene is a std::optional: std::nullopt when the user left it
// unset; plan_scene (pipeline/plan_scene.hpp) derives it from the cloud and reports each value it
// derived. Knobs that no user should need sit in each section's `advanced` struct (YAML: an
// `advanced:` map inside the section; keys "section.advanced.field"); they are documented here and
// still settable. Each stage takes its own slice (the *StageConfig structs at the end). Nothing here
// reads files (see io/config_file.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fcplan/core/airspace.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan {

// How viewpoints are chosen (paper V-C or a lazy greedy set cover, docs/benchmark.md).
enum class ViewpointMethod { kGreedy, kPaper };
// The coverage path: the paper's hierarchy, or one tour over every viewpoint (the GO ablation).
enum class PlanningMode { kHierarchical, kGlobal };

// Each mode's name in YAML, --set and report.json (found by argument-dependent lookup).
constexpr std::array<std::pair<ViewpointMethod, std::string_view>, 2> enum_names(ViewpointMethod) {
  return {{{ViewpointMethod::kGreedy, "greedy"}, {ViewpointMethod::kPaper, "paper"}}};
}
constexpr std::array<std::pair<PlanningMode, std::string_view>, 2> enum_names(PlanningMode) {
  return {{{PlanningMode::kHierarchical, "hierarchical"}, {PlanningMode::kGlobal, "global"}}};
}
template <class E>
constexpr std::string_view enum_name(E value) {
  for (const auto& [e, name] : enum_names(E{}))
    if (e == value) return name;
  return "?";
}

// The camera (BENCHMARK.md: 75 x 55 deg FoV, gimbal pitch [-85, 70] deg), given in one of three ways:
//  - by name: `model` fills every datasheet field and the gimbal's pitch range from the camera table
//    (core/camera_models.hpp) where the user left them unset; values set explicitly win;
//  - by its datasheet: the sensor's size, the focal length and the image size in pixels (all five),
//    from which the field of view follows, and the ground sampling distance (GSD) can be computed;
//  - by its angles alone (hfov_deg, vfov_deg): a camera without a datasheet has no GSD figures.
// Unset angles and range fall back to the benchmark camera's. resolve_camera (camera_setup.hpp)
// fills the fields and says where each came from; the accessors below give the effective values
// of a config whose model has been resolved.
struct CameraConfig {
  std::optional<std::string> model;          // a row of `fcplan config --cameras`
  std::optional<double> sensor_width_mm;     // the sensor's active area
  std::optional<double> sensor_height_mm;
  std::optional<double> focal_length_mm;     // the lens's real (not 35 mm equivalent) focal length
  std::optional<int> image_width_px;         // the photo's size in pixels
  std::optional<int> image_height_px;
  std::optional<double> hfov_deg;            // unset: from the datasheet, else 75
  std::optional<double> vfov_deg;            // unset: from the datasheet, else 55
  std::optional<double> max_range_m;         // unset: from capture.gsd_mm_per_px, else 11
  std::optional<double> pitch_min_deg;       // the gimbal's pitch range; unset: the model's, else -85
  std::optional<double> pitch_max_deg;       //   ... else 70

  static constexpr double kHfovDeg = 75.0, kVfovDeg = 55.0, kRangeM = 11.0, kPitchMinDeg = -85.0, kPitchMaxDeg = 70.0;

  // All five datasheet fields are set.
  bool has_datasheet() const {
    return sensor_width_mm && sensor_height_mm && focal_length_mm && image_width_px && image_height_px;
  }
  // The effective values: as set, else from the datasheet, else the benchmark camera's.
  double hfov() const;
  double vfov() const;
  double range() const { return max_range_m.value_or(kRangeM); }
  double pitch_min() const { return pitch_min_deg.value_or(kPitchMinDeg); }
  double pitch_max() const { return pitch_max_deg.value_or(kPitchMaxDeg); }
  // The larger of the pixel's two sides on the sensor (mm); empty without a datasheet.
  std::optional<double> pixel_pitch_mm() const;
  // The GSD (mm per pixel) on a surface facing the camera at `depth_m` along the optical axis:
  // depth x pixel pitch / focal length. Empty without a datasheet.
  std::optional<double> gsd_mm_per_px(double depth_m) const;

  template <class V> void visit(V&& v) {
    v("model", model); v("sensor_width_mm", sensor_width_mm); v("sensor_height_mm", sensor_height_mm);
    v("focal_length_mm", focal_length_mm); v("image_width_px", image_width_px); v("image_height_px", image_height_px);
    v("hfov_deg", hfov_deg); v("vfov_deg", vfov_deg); v("max_range_m", max_range_m);
    v("pitch_min_deg", pitch_min_deg); v("pitch_max_deg", pitch_max_deg);
  }
  void validate(std::vector<std::string>& problems) const;
};

// The photos the flight takes (the photo schedule) and what a reconstruction needs of them.
struct CaptureConfig {
  static constexpr int kMaxViews = 10;  // the largest min_views

  std::optional<double> gsd_mm_per_px;  // the goal: sets viewpoints.distance_m (where a pixel covers
                                        // this on a surface facing the camera) and camera.max_range_m
                                        // (where it covers 1.25 times this); needs the camera's datasheet
  double front_overlap = 0.7;           // consecutive photos' footprints on the surface share this much
  std::optional<double> interval_s;     // instead: a photo every interval_s (besides those at viewpoints)
  int min_views = 1;                    // K: a point counts as covered once K photos see it
  double min_triangulation_deg = 10.0;  // ... two of which differ in viewing direction by this (0 = off)

  struct Advanced {
    double min_photo_interval_s = 0.5;  // no two photos closer in time (at most two a second); only two
                                        // viewpoints closer than this keep both of theirs
    int footprint_rays = 12;            // rays across the image's width (the height in proportion) that
                                        // sample a photo's footprint on the surface for the overlap
    bool repair_viewpoints = false;     // min_views >= 2: viewpoints for what the photos leave short of
                                        // the rule, then the path, trajectory and photos again
                                        // (viewpoints/multiview_repair.hpp; docs/benchmark.md, issue 25)
  } advanced;

  template <class V> void visit(V&& v) {
    v("gsd_mm_per_px", gsd_mm_per_px); v("front_overlap", front_overlap); v("interval_s", interval_s);
    v("min_views", min_views); v("min_triangulation_deg", min_triangulation_deg);
    Advanced& a = advanced;
    v("advanced.min_photo_interval_s", a.min_photo_interval_s); v("advanced.footprint_rays", a.footprint_rays);
    v("advanced.repair_viewpoints", a.repair_viewpoints);
  }
  void validate(std::vector<std::string>& problems) const;
};

// The scene around the structure: where the flight starts, the ground, the drone's size.
// Positions are in the input cloud's frame (plan_scene moves them into the planner's local frame).
struct SceneConfig {
  std::optional<Vec3> start_m;          // unset: in front of the structure's -y face, at its base
  std::optional<bool> has_ground;       // unset: a ground at ground_z_m (the structure stands on it)
  std::optional<double> ground_z_m;     // unset: the cloud's lowest point (when there is a ground)
  double ground_safe_height_m = 1.5;    // viewpoints at least this far above the ground
  double drone_radius_m = 0.3;
  std::optional<double> map_resolution_m;  // unset: from the structure's size and point spacing

  // Whether there is a ground (false while has_ground is unset).
  bool ground() const { return has_ground.value_or(false); }
  // The lowest height the flight between viewpoints may take: with a ground, the ground plus its
  // safe height less half a map voxel (a viewpoint's voxel centre is at or above it), and at least
  // the drone radius above the ground. Legs that leave or reach a start below it (BENCHMARK.md's
  // MBS start lies below its ground plane) go lower, down to the start. Minus infinity without a
  // ground. Needs ground_z_m and map_resolution_m set when there is a ground.
  double flight_floor_m() const;

  template <class V> void visit(V&& v) {
    v("start_m", start_m); v("has_ground", has_ground); v("ground_z_m", ground_z_m);
    v("ground_safe_height_m", ground_safe_height_m); v("drone_radius_m", drone_radius_m);
    v("map_resolution_m", map_resolution_m);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Dynamic limits of the drone and gimbal (BENCHMARK.md).
struct LimitsConfig {
  double v_max_mps = 2.0;
  double a_max_mps2 = 1.0;
  double j_max_mps3 = 0.5;
  double yaw_rate_max_radps = 1.0;
  double pitch_rate_max_radps = 1.0;

  template <class V> void visit(V&& v) {
    v("v_max_mps", v_max_mps); v("a_max_mps2", a_max_mps2); v("j_max_mps3", j_max_mps3);
    v("yaw_rate_max_radps", yaw_rate_max_radps); v("pitch_rate_max_radps", pitch_rate_max_radps);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Skeleton-based space decomposition (paper IV). Lengths without a unit are in the normalised frame
// (the structure scaled into the unit sphere) or in thinning cells, so that one set of values serves
// scenes of any size; the "_m" fields are metres, 0 meaning "derived from the cloud".
struct SkeletonConfig {
  double prune_length_m = 0.0;        // leaf branches shorter than this are pruned; 0 = derived
  double branch_turn_deg = 45.0;      // split a branch where it turns more than delta (Algorithm 1)
  double branch_max_length_m = 0.0;   // split branches longer than this; 0 = no bound
  bool ground_detect = true;          // set a dominant horizontal ground plane aside (z up)

  struct Advanced {
    int thin_points = 1000;             // points kept for skeleton work, evenly spread (voxel thinning)
    int normal_neighbours = 10;         // k for PCA normals and for the surface neighbourhood graph
    double rosa_radius_min_cells = 3.0; // smallest ROSA neighbourhood radius, in thinning cells
    double rosa_radius = 0.8;           // largest ROSA neighbourhood radius (normalised): the thickest part
    double rosa_slab_cells = 1.0;       // slab half-width around the cutting plane, in thinning cells
    int rosa_iterations = 5;            // cutting-plane normal updates (paper eq. 1)
    int smooth_iterations = 3;          // ROSA position smoothing over the slab neighbours
    int contract_iterations = 3;        // contraction of ROSA points across their direction
    double pivot_radius = 0.05;         // sampling radius for pivotal points (normalised)
    double spur_angle_deg = 35.0;       // a short leaf branch this close in direction to another branch of its joint is a spur
    double ground_min_share = 0.1;      // the ground must hold at least this share of the thinned points
    double oriented_spacing_m = 0.0;    // spacing of oriented points along branches; 0 = derived
    int allocation_neighbours = 4;      // nearest oriented points whose slabs are tried per point
  } advanced;

  template <class V> void visit(V&& v) {
    v("prune_length_m", prune_length_m); v("branch_turn_deg", branch_turn_deg);
    v("branch_max_length_m", branch_max_length_m); v("ground_detect", ground_detect);
    Advanced& a = advanced;
    v("advanced.thin_points", a.thin_points); v("advanced.normal_neighbours", a.normal_neighbours);
    v("advanced.rosa_radius_min_cells", a.rosa_radius_min_cells); v("advanced.rosa_radius", a.rosa_radius);
    v("advanced.rosa_slab_cells", a.rosa_slab_cells); v("advanced.rosa_iterations", a.rosa_iterations);
    v("advanced.smooth_iterations", a.smooth_iterations); v("advanced.contract_iterations", a.contract_iterations);
    v("advanced.pivot_radius", a.pivot_radius); v("advanced.spur_angle_deg", a.spur_angle_deg);
    v("advanced.ground_min_share", a.ground_min_share); v("advanced.oriented_spacing_m", a.oriented_spacing_m);
    v("advanced.allocation_neighbours", a.allocation_neighbours);
  }
  void validate(std::vector<std::string>& problems) const;
};

// The shares of D at which the repair rounds try poses for an uncovered unit, nearest last.
inline constexpr double kRepairDistanceShares[] = {1.0, 0.7, 0.45};

// Skeleton-guided viewpoint generation (paper V).
struct ViewpointConfig {
  std::optional<double> distance_m;      // D: viewpoint distance from the surface (eq. 3); unset:
                                         // from the structure's size and the camera's range
  double safe_margin_m = 0.0;            // inflation beyond the drone radius for viewpoint safety
  std::optional<double> min_clearance_m; // no cloud point closer than this to a viewpoint (0 = off);
                                         // unset: 3 m, or half of D when that is less
  ViewpointMethod method = ViewpointMethod::kGreedy;  // greedy: lazy greedy set cover over eq. 3 and
                                         // normal poses; paper: V-C assignment, gravitation, re-sampling
  bool gravitation = true;               // paper method: the gravitation-like pose updates (eq. 4-5)
  bool set_cover = true;                 // paper method: a final greedy set cover over every pose evaluated
  double coverage_target = 0.995;        // greedy: stop once this share of the cloud's points is seen
                                         // (1 = until advanced.min_gain_points stops it); the tail of a
                                         // greedy cover is many poses that each add a handful of points

  struct Advanced {
    int update_rounds = 5;             // bounded rounds of pose updates and re-sampling (V-C)
    double seed_spacing_m = 1.6;       // initial viewpoints: one per direction class per cell of this
                                       // size (rounded down to map_resolution_m times a power of 2)
    int min_gain_points = 1;           // set cover: stop when the best pose adds fewer points
    double greedy_tolerance = 0.03;    // greedy: take a pose within this share of the best bound
    int max_evaluations_per_pick = 0;  // greedy: after this many new evaluations, take the best pose
                                       // evaluated so far (0 = no cap; a speed knob that costs
                                       // quality: docs/benchmark.md, session 9)
    bool both_sides = true;            // greedy: normal poses on both sides of the surface, not only
                                       // on the side the skeleton's sampling ray leaves by
    bool closer_looks = true;          // repair: where no usual pose sees a unit, poses nearer than
                                       // the repair's 0.45 D down to the clearance, and up to 60
                                       // degrees off its normal (viewpoints/uncovered.hpp)
  } advanced;

  template <class V> void visit(V&& v) {
    v("distance_m", distance_m); v("safe_margin_m", safe_margin_m); v("min_clearance_m", min_clearance_m);
    v("method", method); v("gravitation", gravitation); v("set_cover", set_cover);
    v("coverage_target", coverage_target);
    Advanced& a = advanced;
    v("advanced.update_rounds", a.update_rounds); v("advanced.seed_spacing_m", a.seed_spacing_m);
    v("advanced.min_gain_points", a.min_gain_points); v("advanced.greedy_tolerance", a.greedy_tolerance);
    v("advanced.max_evaluations_per_pick", a.max_evaluations_per_pick); v("advanced.both_sides", a.both_sides);
    v("advanced.closer_looks", a.closer_looks);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Hierarchical coverage planning (paper VI).
struct PlanningConfig {
  PlanningMode mode = PlanningMode::kHierarchical;  // global: the paper's GO ablation
  bool refine = true;                      // junction refinement (Algorithm 2); false = NR ablation
  std::optional<double> junction_radius_m; // unset: a quarter of the viewpoint distance
  int refine_trials = 10000;               // K random 2-opt trials per junction
  bool return_home = true;

  struct Advanced {
    int tsp_iterations = -1;             // kicks of the tour solver per problem; -1 = 4 per node, >= 50;
                                         // a re-solve after path searches starts from the last tour with a quarter
    // A* only for the blocked legs a tour actually uses; the others keep their straight length as a
    // lower bound. false = A* for every blocked pair a subspace has (the paper's full matrix).
    bool lazy_path_search = true;
    // After junction refinement, 2-opt over the whole flight with this many nearest viewpoints of each
    // stop as candidates (the seams between subspaces); 0 = off (the paper's refinement alone).
    int polish_neighbours = 8;
  } advanced;

  template <class V> void visit(V&& v) {
    v("mode", mode); v("refine", refine); v("junction_radius_m", junction_radius_m);
    v("refine_trials", refine_trials); v("return_home", return_home);
    Advanced& a = advanced;
    v("advanced.tsp_iterations", a.tsp_iterations); v("advanced.lazy_path_search", a.lazy_path_search);
    v("advanced.polish_neighbours", a.polish_neighbours);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Trajectory optimisation (paper VI, last part): MINCO minimum-jerk pieces, L-BFGS on total time plus
// penalties, then checks at check_dt_s and a time-stretch fallback when a limit is still exceeded.
struct TrajectoryConfig {
  int max_iterations = 200;            // L-BFGS iterations over all stages (a count, never a time)
  double sample_dt_s = 0.1;            // trajectory.csv sampling

  struct Advanced {
    int samples_per_piece = 8;           // penalty sample intervals per piece (the constraint points)
    double max_piece_length_m = 5.0;     // a stretch longer than this is split into several pieces
                                         // (docs/benchmark.md, "Figures behind constants of the code")
    double corridor_growth_m = 3.0;      // how far a corridor box may grow beyond its stretch, per face
    double corridor_margin_m = 0.1;      // the penalty keeps the trajectory this far inside its corridor
    double energy_weight = 0.01;         // weight of the integrated squared jerk (regularises free knots)
    double dynamics_weight = 1.0e4;      // penalty weight of speed/acceleration/jerk/angular-rate excess
    double corridor_weight = 1.0e4;      // penalty weight of corridor excursions (per m^3)
    double check_dt_s = 0.01;            // after-the-fact check sampling
    double limit_tolerance = 0.02;       // a limit exceeded by more than this fraction is a violation
    int repair_rounds = 8;               // rounds of local time stretching before a global stretch
  } advanced;

  template <class V> void visit(V&& v) {
    v("max_iterations", max_iterations); v("sample_dt_s", sample_dt_s);
    Advanced& a = advanced;
    v("advanced.samples_per_piece", a.samples_per_piece); v("advanced.max_piece_length_m", a.max_piece_length_m);
    v("advanced.corridor_growth_m", a.corridor_growth_m); v("advanced.corridor_margin_m", a.corridor_margin_m);
    v("advanced.energy_weight", a.energy_weight); v("advanced.dynamics_weight", a.dynamics_weight);
    v("advanced.corridor_weight", a.corridor_weight); v("advanced.check_dt_s", a.check_dt_s);
    v("advanced.limit_tolerance", a.limit_tolerance); v("advanced.repair_rounds", a.repair_rounds);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Flying the plan in sorties and with several drones (issue 22; pipeline/sorties.hpp). With the
// defaults (no budget, one drone) the plan is one flight, as without this section.
struct MissionConfig {
  double flight_budget_s = 0.0;       // the longest flight one battery allows, reserve taken off; 0 = one flight
  int drones = 1;                     // drones that fly the sorties, starting together
  std::optional<Vec3> home_m;         // where every sortie starts and ends; unset: scene.start_m
  std::vector<std::array<double, 3>> homes_m;  // one home per drone (overrides home_m); empty: home_m for all
  double separation_m = 5.0;          // drones in the air at once keep this far apart at every sample
  double swap_s = 120.0;              // on the ground between one drone's consecutive sorties (battery swap)

  bool split() const { return flight_budget_s > 0.0 || drones > 1; }
  template <class V> void visit(V&& v) {
    v("flight_budget_s", flight_budget_s); v("drones", drones); v("home_m", home_m); v("homes_m", homes_m);
    v("separation_m", separation_m); v("swap_s", swap_s);
  }
  void validate(std::vector<std::string>& problems) const;
};

// Coverage evaluation (BENCHMARK.md "Coverage metric").
struct EvalConfig {
  std::optional<double> voxel_m;       // occlusion grid; unset: the metric's 0.2 m, coarser only where
                                       // a dense grid of the scene would not fit in memory
  double every_s = 1.0;                // trajectory poses taken for coverage
  double clearance_step_m = 0.1;       // segment check spacing for clearance

  template <class V> void visit(V&& v) {
    v("voxel_m", voxel_m); v("every_s", every_s); v("clearance_step_m", clearance_step_m);
  }
  void validate(std::vector<std::string>& problems) const;
};

// ---- what each stage reads: its own section and the shared ones it needs ------------------------
// A stage is given only its slice; a whole PlannerConfig converts to each. validate() checks those
// sections, the cross-field rules between them and that every value the stage needs is set
// (plan_scene derives the unset ones; a stage called alone needs them given).
struct PlannerConfig;

struct ViewpointStageConfig {
  CameraConfig camera;
  SceneConfig scene;
  ViewpointConfig viewpoints;
  EvalConfig eval;  // the metric's occlusion grid (eval.voxel_m): the stage optimises what it is judged by
  Airspace airspace;  // no viewpoint breaks it; the map marks it as blocked (needs scene.start_m when set)

  ViewpointStageConfig() = default;
  ViewpointStageConfig(const PlannerConfig& config);  // NOLINT: a config converts to its slices
  void validate() const;
};

struct PlanningStageConfig {
  std::uint64_t seed = 1;
  SceneConfig scene;
  LimitsConfig limits;
  PlanningConfig planning;

  PlanningStageConfig() = default;
  PlanningStageConfig(const PlannerConfig& config);  // NOLINT
  void validate() const;
};

struct TrajectoryStageConfig {
  CameraConfig camera;  // the gimbal's pitch range
  SceneConfig scene;
  LimitsConfig limits;
  TrajectoryConfig trajectory;
  Airspace airspace;    // checked: min_airspace_margin_m, a violation within the drone radius

  TrajectoryStageConfig() = default;
  TrajectoryStageConfig(const PlannerConfig& config);  // NOLINT
  void validate() const;
};

struct EvalStageConfig {
  CameraConfig camera;
  SceneConfig scene;  // the drone radius of the clearance figure
  EvalConfig eval;
  CaptureConfig capture;  // the photo figures: K, the triangulation angle, the GSD goal

  EvalStageConfig() = default;
  EvalStageConfig(const PlannerConfig& config);  // NOLINT
  void validate() const;
};

struct CaptureStageConfig {
  CameraConfig camera;
  CaptureConfig capture;

  CaptureStageConfig() = default;
  CaptureStageConfig(const PlannerConfig& config);  // NOLINT
  void validate() const;
};

// The whole planner's configuration: the sections of a YAML file.
struct PlannerConfig {
  std::uint64_t seed = 1;
  CameraConfig camera;
  CaptureConfig capture;
  SceneConfig scene;
  LimitsConfig limits;
  SkeletonConfig skeleton;
  ViewpointConfig viewpoints;
  PlanningConfig planning;
  TrajectoryConfig trajectory;
  EvalConfig eval;
  Airspace airspace;  // core/airspace.hpp
  MissionConfig mission;

  // Visits each section as (name, struct).
  template <class V> void visit_sections(V&& v) {
    v("camera", camera); v("capture", capture); v("scene", scene); v("limits", limits); v("skeleton", skeleton);
    v("viewpoints", viewpoints); v("planning", planning); v("trajectory", trajectory);
    v("eval", eval); v("airspace", airspace); v("mission", mission);
  }

  // Throws ConfigError naming every bad field once ("camera.hfov_deg must be in (0, 180), got -5"),
  // the cross-field rules included. Unset (scene-derived) values are not problems here.
  void validate() const;
};

}  // namespace fcplan
