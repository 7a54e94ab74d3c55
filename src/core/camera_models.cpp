#include "fcplan/core/camera_models.hpp"

#include <algorithm>
#include <array>
#include <vector>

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

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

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
