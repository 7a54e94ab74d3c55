// A plan whose viewpoints see less than their target says so, with what stopped them and the
// setting most likely to fix it (a user's own scan seldom fails for the reason they would guess).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

// The shortfall is reported when viewpoint coverage is more than this many points below
// viewpoints.coverage_target: the cover stops at its target measured on map units, and the
// metric on evaluation points differs from it by a fraction of a point.
inline constexpr double kShortfallMarginPct = 1.0;

struct CoverageShortfall {
  double coverage_pct = 0.0;  // viewpoint coverage: the metric's when evaluated, else the stage's share
  double target_pct = 0.0;    // viewpoints.coverage_target
  // The surface units no viewpoint sees, by the viewpoint stage's reason, as shares of them.
  double occluded_share = 0.0, gimbal_share = 0.0, internal_share = 0.0, airspace_share = 0.0;
  std::vector<std::string> fixes;  // the likeliest first, each naming the setting and its value now
  std::string text() const;        // one line for a warning
};

// nullopt when `coverage_pct` is within kShortfallMarginPct of the target. `config` is the run's
// resolved config, in the frame its values are shown in.
std::optional<CoverageShortfall> coverage_shortfall(double coverage_pct, const ViewpointResult& viewpoints,
                                                    const PlannerConfig& config);

}  // namespace fcplan
