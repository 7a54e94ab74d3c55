#include "export_clearance.hpp"

#include <spdlog/spdlog.h>

#include "fcplan/core/error.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/io/plan_view.hpp"

namespace fcplan::app {

Clearance::Clearance(std::vector<Vec3> points, const io::PlanFolder& plan) {
  PlannerConfig config;
  if (plan.map_resolution_m) config.scene.map_resolution_m = *plan.map_resolution_m;
  if (plan.drone_radius_m) config.scene.drone_radius_m = *plan.drone_radius_m;
  if (plan.safe_margin_m) config.viewpoints.safe_margin_m = *plan.safe_margin_m;
  const double radius = config.scene.drone_radius_m;
  // A leg keeps the drone radius above a known ground, as the trajectory check asks.
  const double floor = plan.has_ground.value_or(false) ? plan.ground_z_m.value_or(0.0) + radius
                                                       : -std::numeric_limits<double>::infinity();
  map_ = build_volumetric_map(points, config);
  tree_ = KdTree(std::move(points));
  safe_ = std::make_unique<SafeSpace>(map_);
  legs_ = std::make_unique<mission::LegClearance>(&tree_, safe_.get(), radius, floor);
}

std::unique_ptr<Clearance> plan_clearance(const std::string& dir, const std::string& cloud_flag,
                                          const io::PlanFolder& plan) {
  constexpr const char* kSynthetic = "synthetic:";
  std::vector<Vec3> points;
  std::string name = cloud_flag.empty() ? plan.input_cloud : cloud_flag;
  if (name.rfind(kSynthetic, 0) == 0) {
    points = scenes::make_scene(name.substr(std::string(kSynthetic).size())).points;
  } else {
    if (name.empty())
      throw InputError(dir + ": report.json names no input cloud; following the trajectory checks every leg against "
                       "the cloud: give the plan's cloud with --cloud FILE (or export with --follow path)");
    const auto file = io::find_cloud(dir, cloud_flag, nlohmann::json{{"input", {{"cloud", name}}}});
    io::CloudReadResult read = io::read_cloud(file.string());
    points = std::move(read.cloud.points);
    for (Vec3& p : points) p += read.cloud.offset_m;  // plan files are in the cloud's input frame
    name = file.string();
  }
  if (points.empty()) throw InputError(name + ": no points; give the plan's cloud with --cloud FILE");
  auto c = std::make_unique<Clearance>(std::move(points), plan);
  spdlog::info("legs checked against {} ({} points) and its map", name, c->points());
  return c;
}

}  // namespace fcplan::app
