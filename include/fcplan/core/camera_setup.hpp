// From the user's camera to the values the stages use: camera.model fills the datasheet and the
// gimbal's range (values the user set win, and are reported), the datasheet gives the field of
// view, and capture.gsd_mm_per_px gives the viewpoint distance and the camera's range. Each value
// filled in is reported, as plan_scene reports the scene-derived ones. No I/O.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/derived_value.hpp"

namespace fcplan {

struct CameraSetup {
  std::vector<DerivedValue> derived;   // each value filled in
  std::vector<std::string> overrides;  // each value the user set that differs from camera.model's
};

// Fills, where unset: the datasheet and the pitch range from camera.model, the field of view from
// the datasheet. A model that is not in the table is left for validate() to report.
void resolve_camera(CameraConfig& camera, CameraSetup* setup = nullptr);

// The viewpoint distance at which one pixel covers capture.gsd_mm_per_px of a surface facing the
// camera (distance = G x focal length / pixel pitch), and the range at which it covers 1.25 G.
// Empty without a GSD or without the camera's datasheet (of a resolved camera).
struct GsdDistances {
  double distance_m = 0.0;
  double range_m = 0.0;
};
inline constexpr double kGsdRangeFactor = 1.25;
std::optional<GsdDistances> gsd_distances(const CameraConfig& camera, const CaptureConfig& capture);

// resolve_camera, then viewpoints.distance_m and camera.max_range_m from the GSD where unset.
// Throws ConfigError when a GSD is given with a distance or range it does not derive (naming both
// keys), or without a datasheet.
CameraSetup resolve_capture(PlannerConfig& config);

}  // namespace fcplan
