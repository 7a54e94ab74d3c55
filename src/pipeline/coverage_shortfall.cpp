#include "fcplan/pipeline/coverage_shortfall.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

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

// What a share of the unseen surface is, in the warning's words.
const char* meaning(UnseenCause c) {
  switch (c) {
    case UnseenCause::kNotChosen: return "is seen by safe poses the cover did not choose";
    case UnseenCause::kGimbal: return "is seen only beyond the gimbal's range";
    case UnseenCause::kClearance: return "is seen only from closer than the clearance allows";
    case UnseenCause::kAirspace: return "is seen only from forbidden airspace";
    case UnseenCause::kEnclosed: return "faces enclosed space (the structure's inside, or the ground)";
    case UnseenCause::kOccludedEverywhere: return "is hidden from every pose within the camera's range";
  }
  return "?";
}

std::vector<std::string> fixes_for(UnseenCause c, const PlannerConfig& config, double extent_m) {
  const auto& sc = config.scene;
  const auto& vp = config.viewpoints;
  const auto& cam = config.camera;
  switch (c) {
    case UnseenCause::kNotChosen: {
      // The cover counts a map voxel seen once its representative point is: the voxel's other
      // points can stay unseen. Finer voxels close that gap (0.4 -> 0.25 m took the demo's
      // box_girder from 97.1 to 99.5 % and its canopy from 95.6 to 99.5 %).
      std::vector<std::string> out{"a finer scene.map_resolution_m (now " + num(sc.map_resolution_m.value_or(0.0)) +
                                   " m): the cover counts a map voxel seen once one of its points is"};
      if (vp.advanced.min_gain_points > 1)
        out.push_back("a lower viewpoints.advanced.min_gain_points (now " + std::to_string(vp.advanced.min_gain_points) +
                      "): safe poses see this surface, but each adds less than that");
      return out;
    }
    case UnseenCause::kGimbal:
      return {"a wider gimbal range, camera.pitch_min_deg .. pitch_max_deg (now " + num(cam.pitch_min()) + " .. " +
              num(cam.pitch_max()) + ")"};
    case UnseenCause::kClearance: {
      const double clearance = vp.min_clearance_m.value_or(0.0);
      std::vector<std::string> out{"a smaller viewpoints.min_clearance_m (now " + num(clearance) +
                                   " m) or scene.drone_radius_m (now " + num(sc.drone_radius_m) + " m)"};
      // A structure in millimetres read as metres is a hundredth of its size: every pose is too close.
      if (extent_m > 0.0 && extent_m < 4.0 * (clearance + sc.drone_radius_m))
        out.push_back("--scale if the cloud is not in metres (it spans " + num(extent_m) + " m; --scale 1000 for "
                      "kilometres, or check the file's units)");
      return out;
    }
    case UnseenCause::kAirspace:
      return {"moving the airspace limits (airspace.*) if the site allows: some surface is seen only from inside them"};
    case UnseenCause::kEnclosed:
      if (sc.ground())
        return {"scene.has_ground: false (now true, ground at z = " + num(sc.ground_z_m.value_or(0.0)) +
                " m) if the structure does not stand on the ground"};
      return {};
    case UnseenCause::kOccludedEverywhere:
      return {"a longer camera.max_range_m (now " + num(cam.range()) +
              " m) if the hidden surface lies deeper in the structure than the camera reaches"};
  }
  return {};
}

// The causes, largest share first.
std::array<int, kUnseenCauses> largest_first(const std::array<double, kUnseenCauses>& share) {
  std::array<int, kUnseenCauses> order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return share[a] > share[b]; });
  return order;
}

}  // namespace

std::string CoverageShortfall::text() const {
  std::string t = "viewpoint coverage " + pct(coverage_pct) + " is below its target " + pct(target_pct) + "; of the " +
                  (basis == "units" ? "surface" : "points") + " no viewpoint sees";
  bool first = true;
  for (int c : largest_first(share))
    if (share[c] > 0.0) {
      t += std::string(first ? ", " : "; ") + pct(100.0 * share[c]) + " " + meaning(static_cast<UnseenCause>(c)) +
           " (" + unseen_cause_name(static_cast<UnseenCause>(c)) + ")";
      first = false;
    }
  if (!fixes.empty()) {
    t += "; try ";
    for (std::size_t k = 0; k < fixes.size(); ++k) t += (k ? ", or " : "") + fixes[k];
  }
  return t;
}

std::optional<CoverageShortfall> coverage_shortfall(double coverage_pct, const ViewpointResult& viewpoints,
                                                    const UnseenReasons* unseen, const PlannerConfig& config,
                                                    double extent_m) {
  const double target_pct = 100.0 * config.viewpoints.coverage_target;
  if (!(coverage_pct < target_pct - kShortfallMarginPct)) return std::nullopt;
  CoverageShortfall s;
  s.coverage_pct = coverage_pct;
  s.target_pct = target_pct;
  std::array<double, kUnseenCauses> count{};
  if (unseen) {
    for (int c = 0; c < kUnseenCauses; ++c) count[c] = static_cast<double>(unseen->count[c]);
  } else {
    s.basis = "units";
    count[static_cast<int>(UnseenCause::kClearance)] = viewpoints.unseen_internal;
    count[static_cast<int>(UnseenCause::kGimbal)] = viewpoints.unseen_gimbal;
    count[static_cast<int>(UnseenCause::kOccludedEverywhere)] = viewpoints.unseen_occluded;
    count[static_cast<int>(UnseenCause::kAirspace)] = viewpoints.unseen_airspace;
  }
  const double total = std::accumulate(count.begin(), count.end(), 0.0);
  if (total > 0.0)
    for (int c = 0; c < kUnseenCauses; ++c) s.share[c] = count[c] / total;
  // Each reason's fixes, in the order of the reasons' shares.
  for (int c : largest_first(s.share))
    if (s.share[c] > 0.0)
      for (std::string& f : fixes_for(static_cast<UnseenCause>(c), config, extent_m)) s.fixes.push_back(std::move(f));
  return s;
}

}  // namespace fcplan
