#include "fcplan/pipeline/coverage_shortfall.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

namespace fcplan {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", v);
  return buf;
}

}  // namespace

std::string CoverageShortfall::text() const {
  std::string t = "viewpoint coverage " + pct(coverage_pct) + " is below its target " + pct(target_pct) +
                  "; of the surface no viewpoint sees, " + pct(100.0 * internal_share) +
                  " has no safe pose near it, " + pct(100.0 * gimbal_share) + " only beyond the gimbal's range, " +
                  pct(100.0 * occluded_share) + " is occluded from every pose tried";
  if (airspace_share > 0.0) t += ", " + pct(100.0 * airspace_share) + " is seen only from forbidden airspace";
  if (!fixes.empty()) {
    t += "; try ";
    for (std::size_t k = 0; k < fixes.size(); ++k) t += (k ? ", or " : "") + fixes[k];
  }
  return t;
}

std::optional<CoverageShortfall> coverage_shortfall(double coverage_pct, const ViewpointResult& viewpoints,
                                                    const PlannerConfig& config) {
  const double target_pct = 100.0 * config.viewpoints.coverage_target;
  if (!(coverage_pct < target_pct - kShortfallMarginPct)) return std::nullopt;
  CoverageShortfall s;
  s.coverage_pct = coverage_pct;
  s.target_pct = target_pct;
  const double unseen =
      viewpoints.unseen_occluded + viewpoints.unseen_gimbal + viewpoints.unseen_internal + viewpoints.unseen_airspace;
  if (unseen > 0) {
    s.occluded_share = viewpoints.unseen_occluded / unseen;
    s.gimbal_share = viewpoints.unseen_gimbal / unseen;
    s.internal_share = viewpoints.unseen_internal / unseen;
    s.airspace_share = viewpoints.unseen_airspace / unseen;
  }
  // Each reason's fixes, tried in the order of the reasons' shares.
  const auto& sc = config.scene;
  const auto& vp = config.viewpoints;
  const auto& cam = config.camera;
  std::vector<std::string> internal;
  if (sc.ground())
    internal.push_back("scene.has_ground: false (now true, ground at z = " + num(sc.ground_z_m.value_or(0.0)) +
                       " m) if the structure does not stand on the ground");
  internal.push_back("a smaller viewpoints.min_clearance_m (now " + num(vp.min_clearance_m.value_or(0.0)) +
                     " m) or scene.drone_radius_m (now " + num(sc.drone_radius_m) + " m)");
  const std::vector<std::string> gimbal{"a wider gimbal range, camera.pitch_min_deg .. pitch_max_deg (now " +
                                        num(cam.pitch_min()) + " .. " + num(cam.pitch_max()) + ")"};
  const std::vector<std::string> occluded{"a shorter viewpoints.distance_m (now " + num(vp.distance_m.value_or(0.0)) +
                                          " m) for closer looks into the structure"};
  const std::vector<std::string> airspace{"moving the airspace limits (airspace.*) if the site allows: some surface "
                                          "is seen only from inside them"};
  std::array<std::pair<double, const std::vector<std::string>*>, 4> order{{{s.internal_share, &internal},
                                                                           {s.gimbal_share, &gimbal},
                                                                           {s.occluded_share, &occluded},
                                                                           {s.airspace_share, &airspace}}};
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [share, fixes] : order)
    if (share > 0.0) s.fixes.insert(s.fixes.end(), fixes->begin(), fixes->end());
  return s;
}

}  // namespace fcplan
