#include "fcplan/core/camera_setup.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/camera_models.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan {
namespace {

std::string number(double v, int decimals = 4) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  std::string out = s.str();
  // 12.0200 -> 12.02, 90.0000 -> 90
  while (out.find('.') != std::string::npos && (out.back() == '0' || out.back() == '.')) {
    const bool dot = out.back() == '.';
    out.pop_back();
    if (dot) break;
  }
  return out;
}
std::string number(int v) { return std::to_string(v); }

// Fills `field` from the model's `value` when unset; when set to something else, records that the
// user's value wins.
template <class T>
void from_model(std::optional<T>& field, T value, const char* key, const CameraModel& row, CameraSetup* setup) {
  if (!field) {
    field = value;
    if (setup) setup->derived.push_back({std::string("camera.") + key, number(value), "camera.model " + std::string(row.name)});
  } else if (*field != value && setup) {
    setup->overrides.push_back(std::string("camera.") + key + " = " + number(*field) + " is set explicitly and wins over camera.model " +
                               std::string(row.name) + "'s " + number(value));
  }
}

}  // namespace

void resolve_camera(CameraConfig& camera, CameraSetup* setup) {
  if (camera.model) {
    if (const CameraModel* row = find_camera_model(*camera.model)) {
      from_model(camera.sensor_width_mm, row->sensor_width_mm, "sensor_width_mm", *row, setup);
      from_model(camera.sensor_height_mm, row->sensor_height_mm, "sensor_height_mm", *row, setup);
      from_model(camera.focal_length_mm, row->focal_length_mm, "focal_length_mm", *row, setup);
      from_model(camera.image_width_px, row->image_width_px, "image_width_px", *row, setup);
      from_model(camera.image_height_px, row->image_height_px, "image_height_px", *row, setup);
      from_model(camera.pitch_min_deg, row->pitch_min_deg, "pitch_min_deg", *row, setup);
      from_model(camera.pitch_max_deg, row->pitch_max_deg, "pitch_max_deg", *row, setup);
    }
  }
  if (!camera.has_datasheet()) return;
  // The field of view of the datasheet; an angle set explicitly wins (and is said to).
  const auto angle = [&](std::optional<double>& field, double from_sheet, const char* key, const char* side) {
    const std::string reason = std::string("the datasheet: 2 atan(sensor ") + side + " / 2 focal length)";
    if (!field) {
      field = from_sheet;
      if (setup) setup->derived.push_back({std::string("camera.") + key, number(from_sheet, 2), reason});
    } else if (std::abs(*field - from_sheet) > 0.05 && setup) {
      setup->overrides.push_back(std::string("camera.") + key + " = " + number(*field, 2) +
                                 " is set explicitly and wins over the datasheet's " + number(from_sheet, 2) +
                                 " (the GSD figures still use the datasheet)");
    }
  };
  CameraConfig sheet_only = camera;
  sheet_only.hfov_deg.reset();
  sheet_only.vfov_deg.reset();
  angle(camera.hfov_deg, sheet_only.hfov(), "hfov_deg", "width");
  angle(camera.vfov_deg, sheet_only.vfov(), "vfov_deg", "height");
}

std::optional<GsdDistances> gsd_distances(const CameraConfig& camera, const CaptureConfig& capture) {
  if (!capture.gsd_mm_per_px || !(*capture.gsd_mm_per_px > 0.0)) return std::nullopt;
  const auto at_one_metre = camera.gsd_mm_per_px(1.0);
  if (!at_one_metre || !(*at_one_metre > 0.0)) return std::nullopt;
  GsdDistances d;
  d.distance_m = *capture.gsd_mm_per_px / *at_one_metre;
  d.range_m = kGsdRangeFactor * d.distance_m;
  return d;
}

CameraSetup resolve_capture(PlannerConfig& config) {
  config.validate();  // a GSD against a distance or range it does not derive, a missing datasheet
  CameraSetup setup;
  resolve_camera(config.camera, &setup);
  const auto d = gsd_distances(config.camera, config.capture);
  if (!d) return setup;
  const std::string why = "capture.gsd_mm_per_px = " + number(*config.capture.gsd_mm_per_px) + " mm/px with this camera";
  if (!config.viewpoints.distance_m) {
    config.viewpoints.distance_m = d->distance_m;
    setup.derived.push_back({"viewpoints.distance_m", number(d->distance_m), why + ": one pixel covers the GSD on a surface facing it"});
  }
  if (!config.camera.max_range_m) {
    config.camera.max_range_m = d->range_m;
    setup.derived.push_back({"camera.max_range_m", number(d->range_m), why + ": one pixel covers 1.25 times the GSD"});
  }
  return setup;
}

}  // namespace fcplan
