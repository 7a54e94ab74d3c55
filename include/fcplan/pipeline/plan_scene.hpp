// plan_scene: the one call that plans a user's cloud with a user's config, for every front end
// (the command line, the Python module, a program linking the library). It
//   1. checks the config (ConfigError naming every bad field once);
//   2. moves the config into the cloud's local frame (frame.hpp);
//   3. fills in the camera from its model and datasheet, the viewpoint distance and camera range
//      from the GSD goal (core/camera_setup.hpp), then derives each value the user left unset from
//      the cloud (scene_defaults.hpp), and reports each;
//   4. refuses hopeless settings before any stage runs (a start kilometres from the structure);
//   5. runs the pipeline (pipeline.hpp) and, unless told not to, evaluates the plan;
//   6. says when the viewpoints fall short of their coverage target, and why (coverage_shortfall.hpp).
// Values in, a ScenePlan out; no I/O.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/eval/photo_views.hpp"
#include "fcplan/pipeline/coverage_shortfall.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/pipeline/frame.hpp"
#include "fcplan/pipeline/pipeline.hpp"
#include "fcplan/pipeline/scene_defaults.hpp"

namespace fcplan {

struct ScenePlan;

struct SceneOptions {
  bool trajectory = true;  // optimise the trajectory after the coverage path
  bool evaluate = true;    // the coverage metric on the evaluation cloud
  // The cloud to evaluate on, with its own offset (io::read_cloud's); the input cloud when unset.
  std::optional<SurfaceCloud> eval_cloud;
  // Called once the config is resolved (derived values known), before the first stage.
  std::function<void(const ScenePlan&)> on_setup;
  std::function<void(PipelineStage, const Plan&)> on_stage;  // as PipelineOptions::on_stage
};

struct ScenePlan {
  LocalFrame frame;                   // the cloud's: input = local + frame.offset_m
  Aabb bounds;                        // of the cloud, local frame
  double spacing_m = 0.0;             // median point spacing of the cloud
  PlannerConfig config;               // what the run used, every value set, in the input frame
  PlannerConfig local_config;         // the same in the local frame (what the stages got)
  std::vector<DerivedValue> derived;  // each value plan_scene filled in, in order
  std::vector<std::string> camera_overrides;  // values set explicitly that differ from camera.model's
  Plan plan;                          // local frame
  std::optional<eval::Metrics> metrics;  // unless SceneOptions::evaluate is false
  std::optional<eval::CaptureMetrics> capture;  // the photos' figures, when evaluated and there are photos
  std::optional<UnseenReasons> unseen;  // why each evaluation point no viewpoint sees is unseen, when evaluated
  std::size_t eval_points = 0;        // points of the evaluation cloud
  double eval_ms = 0.0;
  // Set when viewpoint coverage falls more than a point short of viewpoints.coverage_target: the
  // front ends warn with its text (the folder is still written).
  std::optional<CoverageShortfall> shortfall;
};

// Throws ConfigError (bad or hopeless settings), PlanningError (a cloud or scene the stages cannot
// work with) with messages that name the field or value and the fix.
ScenePlan plan_scene(const SurfaceCloud& cloud, const PlannerConfig& config, const SceneOptions& options = {});

// The coverage metric for a trajectory and/or viewpoints in the cloud's input frame, with the
// config's unset evaluation values derived from the cloud (eval.voxel_m).
eval::Metrics evaluate_scene(const SurfaceCloud& cloud, const std::vector<TimedPose>& trajectory,
                             const std::vector<Pose>& viewpoints, const PlannerConfig& config);
// The capture figures of photos (input frame) on the cloud, likewise.
eval::CaptureMetrics evaluate_photos(const SurfaceCloud& cloud, const std::vector<TimedPose>& photos,
                                     const PlannerConfig& config);

// The plan's trajectory samples, viewpoints and photos as the metric takes them (local frame). With
// sorties, theirs, flown back to back on one clock (the metric's execution time is then the
// sorties' total flight time, its length their summed length).
std::vector<TimedPose> trajectory_poses(const Plan& plan);
std::vector<TimedPose> photo_poses(const Plan& plan);
std::vector<Pose> viewpoint_poses(const Plan& plan);

}  // namespace fcplan
