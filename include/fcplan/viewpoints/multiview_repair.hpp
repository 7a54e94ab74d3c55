// Viewpoints for multi-view coverage (capture.min_views, capture.min_triangulation_deg): after the
// flight's photos are known (the schedule and the photos added for the rule, capture/multiview.hpp),
// the surface units they still leave short of the rule get viewpoints of their own, chosen by the
// greedy K-cover (k_cover.hpp) with the photos' views counted first. Candidates look back at short
// units from directions 25 degrees off the mean direction their photos see them from (so that a
// new view can triangulate with the old), at distance D and closer, each kept when safe and seeing
// its unit. The pipeline then plans the path again over all viewpoints.
#pragma once

#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/viewpoints/k_cover.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

struct MultiViewRepair {
  std::vector<Viewpoint> added;      // subspace: that of the nearest viewpoint of the plan
  std::uint64_t short_points = 0;    // points of the units short of the rule under the photos
  std::uint64_t repaired_points = 0; // of them, brought to it by the added viewpoints
  int candidates = 0;                // poses evaluated
  double time_ms = 0.0;
};

// `viewpoints`: the stage's result (its map and viewpoints); `photos`: the flight's photo poses.
MultiViewRepair repair_multiview(const SurfaceCloud& cloud, const ViewpointResult& viewpoints,
                                 const std::vector<Pose>& photos, const ViewpointStageConfig& config,
                                 const MultiViewRule& rule);

}  // namespace fcplan
