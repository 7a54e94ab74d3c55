// `fcplan config`: prints the resolved configuration (defaults, file, overrides, a camera model's
// values) as YAML, the list of valid keys, or the camera table. Useful to see what a preset sets
// and to start a config of one's own.
#include <cstdio>
#include <iostream>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/core/camera_models.hpp"
#include "fcplan/core/camera_setup.hpp"
#include "fcplan/io/config_file.hpp"

namespace fcplan::app {
namespace {

// One line per camera.model row: what `camera.model: NAME` sets.
void print_cameras() {
  std::printf("%-14s %-19s %-8s %-11s %-13s %-11s %s\n", "camera.model", "sensor mm", "focal mm", "pixels",
              "fov deg", "pitch deg", "camera");
  for (const CameraModel& m : camera_models()) {
    CameraConfig c;
    c.model = std::string(m.name);
    resolve_camera(c);
    char sensor[24], pixels[24], fov[24], pitch[24];
    std::snprintf(sensor, sizeof sensor, "%.2f x %.2f", m.sensor_width_mm, m.sensor_height_mm);
    std::snprintf(pixels, sizeof pixels, "%d x %d", m.image_width_px, m.image_height_px);
    std::snprintf(fov, sizeof fov, "%.1f x %.1f", c.hfov(), c.vfov());
    std::snprintf(pitch, sizeof pitch, "%+.0f .. %+.0f", m.pitch_min_deg, m.pitch_max_deg);
    std::printf("%-14s %-19s %-8.2f %-11s %-13s %-11s %s\n", std::string(m.name).c_str(), sensor, m.focal_length_mm, pixels,
                fov, pitch, std::string(m.description).c_str());
  }
  std::printf("\nSources: docs/cameras.md. Values set explicitly (camera.hfov_deg, ...) win over the model's.\n");
}

}  // namespace

void register_config(CLI::App& app) {
  auto* cmd = app.add_subcommand("config", "Print the resolved configuration as YAML");
  auto flags = std::make_shared<ConfigFlags>();
  auto keys = std::make_shared<bool>(false);
  auto cameras = std::make_shared<bool>(false);
  flags->add_to(cmd);
  cmd->add_flag("--keys", *keys, "List every valid key instead");
  cmd->add_flag("--cameras", *cameras, "List the cameras camera.model names (sensor, lens, pixels, gimbal)");
  cmd->callback([flags, keys, cameras] {
    const int rc = guarded([&] {
      if (*keys) {
        for (const auto& k : io::config_keys()) std::cout << k << "\n";
        return 0;
      }
      if (*cameras) {
        print_cameras();
        return 0;
      }
      PlannerConfig config = flags->load();
      resolve_capture(config);
      std::cout << io::to_yaml(config);
      return 0;
    });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
