#include "fcplan/pipeline/scene_defaults.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace fcplan {
namespace {

double round_to(double v, double step) { return std::max(step, std::round(v / step) * step); }

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string fixed3(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

// The evaluation grid: the metric's 0.2 m, coarser only where a dense grid would not fit in memory.
void fit_eval_voxel(EvalConfig& eval, double size, const std::string& size_text, std::vector<DerivedValue>& notes) {
  if (eval.voxel_m) return;
  constexpr double kMetricVoxelM = 0.2;
  if (size / kMetricVoxelM > 600.0) {
    eval.voxel_m = round_to(size / 600.0, 0.05);
    notes.push_back({"eval.voxel_m", number(*eval.voxel_m), size_text + ": a 0.2 m grid would not fit in memory"});
  } else {
    eval.voxel_m = kMetricVoxelM;
    notes.push_back({"eval.voxel_m", number(kMetricVoxelM), "the metric's grid"});
  }
}

std::string size_text_of(double size) {
  std::ostringstream s;
  s << "from the " << std::round(size * 10) / 10 << " m extent";
  return s.str();
}

}  // namespace

std::vector<DerivedValue> fit_eval_to_scene(EvalConfig& eval, const Aabb& bounds) {
  std::vector<DerivedValue> notes;
  const double size = std::max(bounds.extent().maxCoeff(), 0.0);
  fit_eval_voxel(eval, size, size_text_of(size), notes);
  return notes;
}

std::vector<DerivedValue> fit_defaults_to_scene(PlannerConfig& config, const Aabb& bounds, double spacing_m,
                                                const LocalFrame& frame) {
  std::vector<DerivedValue> notes;
  const double size = bounds.extent().maxCoeff();
  if (!(size > 0.0)) return notes;
  const std::string size_text = size_text_of(size);
  SceneConfig& scene = config.scene;
  ViewpointConfig& vp = config.viewpoints;

  // Map resolution: the paper's 0.4 m at 40-100 m; finer for small structures, never finer than
  // the point spacing (a voxel should hold points of one surface patch). Not coarser either: the
  // cover counts a voxel seen once one of its points is, and at 1.5 spacings the demo's canopy
  // was 95.6 % covered where the cover counted 99.5 % (docs/benchmark.md, "Derived map resolution").
  if (!scene.map_resolution_m) {
    const double spacing = spacing_m > 0 ? spacing_m : size / 300.0;
    scene.map_resolution_m = std::clamp(round_to(std::max(size / 200.0, 1.0 * spacing), 0.05), 0.05, 1.0);
    notes.push_back({"scene.map_resolution_m", number(*scene.map_resolution_m), size_text + " and point spacing"});
  }
  // Viewpoint distance: the paper's 8 m (with an 11 m range) for 70-100 m structures and 6 m for
  // the 38 m statue; about 15 % of the size, and always inside the camera's range.
  if (!vp.distance_m) {
    const double d = std::min(0.73 * config.camera.range(), std::max(1.5, 0.15 * size));
    vp.distance_m = std::round(d * 10) / 10;
    notes.push_back({"viewpoints.distance_m", number(*vp.distance_m), size_text + " and camera range"});
  }
  // Viewpoint clearance: the presets keep viewpoints 3 m from every point at D = 6-8 m; a viewpoint
  // at D must be able to keep it, so for a small structure it is half of D.
  if (!vp.min_clearance_m) {
    constexpr double kClearanceM = 3.0;
    if (kClearanceM > 0.5 * *vp.distance_m) {
      vp.min_clearance_m = std::round(0.5 * *vp.distance_m * 10) / 10;
      notes.push_back({"viewpoints.min_clearance_m", number(*vp.min_clearance_m), "half the viewpoint distance"});
    } else {
      vp.min_clearance_m = kClearanceM;
      notes.push_back({"viewpoints.min_clearance_m", number(kClearanceM), "the presets' clearance"});
    }
  }
  // Junction refinement radius: the paper's 1.5-2.0 m at D = 6-8 m.
  if (!config.planning.junction_radius_m) {
    config.planning.junction_radius_m = std::round(0.25 * *vp.distance_m * 10) / 10;
    notes.push_back({"planning.junction_radius_m", number(*config.planning.junction_radius_m),
                     "a quarter of the viewpoint distance"});
  }
  fit_eval_voxel(config.eval, size, size_text, notes);
  // Ground: a structure stands on the ground, so with neither value set the ground is the cloud's
  // lowest point, and no viewpoint goes below it plus scene.ground_safe_height_m (a reviewer's
  // building mesh, its base at z = 0, got viewpoints at z = -1.5 m). With has_ground set but not
  // ground_z_m, the same height; with ground_z_m set alone, a ground there.
  if (!scene.has_ground) {
    scene.has_ground = true;
    notes.push_back({"scene.has_ground", "true",
                     scene.ground_z_m ? "scene.ground_z_m is set"
                                      : "the structure stands on the ground; set scene.has_ground: false for a "
                                        "structure to fly under"});
  }
  if (*scene.has_ground && !scene.ground_z_m) {
    scene.ground_z_m = bounds.min.z();
    notes.push_back({"scene.ground_z_m", fixed3(frame.to_input(bounds.min).z()), "the cloud's lowest point"});
  }
  // Start: outside the structure, in front of its -y face, at its base (above the ground).
  if (!scene.start_m) {
    const double z = *scene.has_ground ? *scene.ground_z_m + scene.ground_safe_height_m : bounds.min.z();
    scene.start_m = Vec3(0.5 * (bounds.min.x() + bounds.max.x()), bounds.min.y() - *vp.distance_m, z);
    const Vec3 start = frame.to_input(*scene.start_m);
    notes.push_back({"scene.start_m", "[" + fixed3(start.x()) + ", " + fixed3(start.y()) + ", " + fixed3(start.z()) + "]",
                     "in front of the structure's -y face; set scene.start_m to where you take off"});
  }
  return notes;
}

}  // namespace fcplan
