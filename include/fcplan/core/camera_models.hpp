// The cameras a survey crew flies, by name (`camera.model: mavic3e_wide`): each row is the camera's
// datasheet (sensor, lens, pixels) and its gimbal's pitch range, taken from the maker's published
// specification (docs/cameras.md cites each one). `fcplan config --cameras` lists them.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace fcplan {

struct CameraModel {
  std::string_view name;         // the camera.model value
  std::string_view description;  // aircraft and camera, as the maker names them
  double sensor_width_mm, sensor_height_mm, focal_length_mm;
  int image_width_px, image_height_px;
  double pitch_min_deg, pitch_max_deg;  // the gimbal's controllable pitch range (up > 0)
};

// Every row, in the order `fcplan config --cameras` prints them.
std::span<const CameraModel> camera_models();

// The row named `name`, or nullptr.
const CameraModel* find_camera_model(std::string_view name);

// The row name closest to `name` (for "did you mean"), empty when none is close.
std::string closest_camera_model(std::string_view name);

}  // namespace fcplan
