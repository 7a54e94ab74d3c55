#include "fcplan/core/camera_models.hpp"

#include <algorithm>
#include <array>

#include "fcplan/core/edit_distance.hpp"

namespace fcplan {
namespace {

// docs/cameras.md gives each row's source and how the numbers follow from it: the sensor from its
// published size (or type), the image size in pixels, the focal length as published or from the
// published field of view, and the gimbal's controllable pitch range within the planner's
// -90 .. +90 degrees.
constexpr std::array<CameraModel, 6> kModels = {{
    {"mavic3e_wide", "DJI Mavic 3 Enterprise, wide camera (4/3 CMOS, 20 MP, 24 mm eq.)", 17.3, 13.0, 12.02, 5280, 3956,
     -90.0, 35.0},
    {"m30_wide", "DJI Matrice 30, wide camera (1/2\" CMOS, 12 MP, 24 mm eq.)", 6.4, 4.8, 4.44, 4000, 3000, -90.0, 30.0},
    {"m4e_wide", "DJI Matrice 4E, wide camera (4/3 CMOS, 20 MP, 24 mm eq.)", 17.3, 13.0, 12.02, 5280, 3956, -90.0, 35.0},
    {"p1_35mm", "DJI Zenmuse P1 with the DL 35 mm F2.8 lens (full frame, 45 MP)", 35.9, 24.0, 35.0, 8192, 5460, -90.0,
     40.0},
    {"h20_wide", "DJI Zenmuse H20, wide camera (1/2.3\" CMOS, 12 MP, 4.5 mm)", 6.36, 4.77, 4.5, 4056, 3040, -90.0, 30.0},
    {"x10_wide", "Skydio X10, wide camera (1/1.28\" CMOS, 50 MP)", 10.0, 7.5, 6.93, 8192, 6144, -90.0, 90.0},
}};

}  // namespace

std::span<const CameraModel> camera_models() { return kModels; }

const CameraModel* find_camera_model(std::string_view name) {
  for (const CameraModel& m : kModels)
    if (m.name == name) return &m;
  return nullptr;
}

std::string closest_camera_model(std::string_view name) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const CameraModel& m : kModels) {
    const std::size_t d = edit_distance(name, m.name);
    if (d < best_d) best_d = d, best = std::string(m.name);
  }
  return best_d <= std::max<std::size_t>(3, name.size() / 2) ? best : "";
}

}  // namespace fcplan
