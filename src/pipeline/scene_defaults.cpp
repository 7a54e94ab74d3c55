#include "fcplan/pipeline/scene_defaults.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace fcplan {
namespace {

double round_to(double v, double step) { return std::max(step, std::round(v / step) * step); }

std::string describe(const std::string& key, double value, const std::string& why) {
  std::ostringstream s;
  s << key << " = " << value << " (" << why << ")";
  return s.str();
}

}  // namespace

std::vector<std::string> fit_defaults_to_scene(PlannerConfig& config, const std::set<std::string>& user_keys,
                                               const Aabb& bounds, double spacing_m, const Vec3& frame_offset) {
  std::vector<std::string> notes;
  const auto unset = [&](const std::string& key) { return !user_keys.count(key); };
  const double size = bounds.extent().maxCoeff();
  if (!(size > 0.0)) return notes;
  std::ostringstream size_text;
  size_text << "from the " << std::round(size * 10) / 10 << " m extent";

  // Map resolution: the paper's 0.4 m at 40-100 m; finer for small structures, never finer than
  // the point spacing allows (a voxel should hold points of one surface patch).
  if (unset("scene.map_resolution_m")) {
    const double spacing = spacing_m > 0 ? spacing_m : size / 300.0;
    config.scene.map_resolution_m = std::clamp(round_to(std::max(size / 200.0, 1.5 * spacing), 0.05), 0.05, 1.0);
    notes.push_back(describe("scene.map_resolution_m", config.scene.map_resolution_m, size_text.str() + " and point spacing"));
  }
  // Viewpoint distance: the paper's 8 m (with an 11 m range) for 70-100 m structures and 6 m for
  // the 38 m statue; about 15 % of the size, and always inside the camera's range.
  if (unset("viewpoints.distance_m")) {
    const double d = std::min(0.73 * config.camera.max_range_m, std::max(1.5, 0.15 * size));
    config.viewpoints.distance_m = std::round(d * 10) / 10;
    notes.push_back(describe("viewpoints.distance_m", config.viewpoints.distance_m, size_text.str() + " and camera range"));
  }
  // Viewpoint clearance: the presets keep viewpoints 3 m from every point at D = 6-8 m; a viewpoint
  // at D must be able to keep it, so for a small structure it is half of D.
  if (unset("viewpoints.min_clearance_m") && config.viewpoints.min_clearance_m > 0.5 * config.viewpoints.distance_m) {
    config.viewpoints.min_clearance_m = std::round(0.5 * config.viewpoints.distance_m * 10) / 10;
    notes.push_back(describe("viewpoints.min_clearance_m", config.viewpoints.min_clearance_m, "half the viewpoint distance"));
  }
  // Junction refinement radius: the paper's 1.5-2.0 m at D = 6-8 m.
  if (unset("planning.junction_radius_m")) {
    config.planning.junction_radius_m = std::round(0.25 * config.viewpoints.distance_m * 10) / 10;
    notes.push_back(describe("planning.junction_radius_m", config.planning.junction_radius_m, "a quarter of the viewpoint distance"));
  }
  // The evaluation grid: the metric's 0.2 m, coarser only where a dense grid would not fit in memory.
  if (unset("eval.voxel_m") && size / config.eval.voxel_m > 600.0) {
    config.eval.voxel_m = round_to(size / 600.0, 0.05);
    notes.push_back(describe("eval.voxel_m", config.eval.voxel_m, size_text.str() + ": a 0.2 m grid would not fit in memory"));
  }
  // Ground: a structure stands on the ground, so with neither key set the ground is the cloud's
  // lowest point, and no viewpoint goes below it plus scene.ground_safe_height_m (a reviewer's
  // building mesh, its base at z = 0, got viewpoints at z = -1.5 m). With has_ground set but not
  // ground_z_m, the same height; with ground_z_m set alone, a ground there.
  if (unset("scene.has_ground") && unset("scene.ground_z_m")) {
    config.scene.has_ground = true;
    config.scene.ground_z_m = bounds.min.z();
    std::ostringstream g;
    g << std::fixed << std::setprecision(3) << "scene.has_ground = true, scene.ground_z_m = " << bounds.min.z() + frame_offset.z()
      << " (the cloud's lowest point; set scene.has_ground: false for a structure to fly under)";
    notes.push_back(g.str());
  } else if (unset("scene.has_ground")) {  // ground_z_m set alone: a ground there
    config.scene.has_ground = true;
    notes.push_back("scene.has_ground = true (scene.ground_z_m is set)");
  } else if (config.scene.has_ground && unset("scene.ground_z_m")) {
    config.scene.ground_z_m = bounds.min.z();
    std::ostringstream g;
    g << std::fixed << std::setprecision(3) << "scene.ground_z_m = " << bounds.min.z() + frame_offset.z()
      << " (the cloud's lowest point)";
    notes.push_back(g.str());
  }
  // Start: outside the structure, in front of its -y face, at its base (above the ground).
  if (unset("scene.start_m")) {
    const double z = config.scene.has_ground ? config.scene.ground_z_m + config.scene.ground_safe_height_m : bounds.min.z();
    config.scene.start_m = Vec3(0.5 * (bounds.min.x() + bounds.max.x()), bounds.min.y() - config.viewpoints.distance_m, z);
    std::ostringstream s;
    const Vec3 start = config.scene.start_m + frame_offset;
    s << std::fixed << std::setprecision(3) << "scene.start_m = [" << start.x() << ", " << start.y() << ", " << start.z() << "] (in front of the structure's -y face; set scene.start_m to where you take off)";
    notes.push_back(s.str());
  }
  return notes;
}

}  // namespace fcplan
