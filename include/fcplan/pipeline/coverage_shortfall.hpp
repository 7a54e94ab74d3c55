// A plan whose viewpoints see less than their target says so, with why the rest is unseen and the
// setting most likely to fix it (a user's own scan seldom fails for the reason they would guess).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

// The shortfall is reported when viewpoint coverage is more than this many points below
// viewpoints.coverage_target: the cover stops at its target measured on map units, and the
// metric on evaluation points differs from it by a fraction of a point.
inline constexpr double kShortfallMarginPct = 1.0;

struct CoverageShortfall {
  double coverage_pct = 0.0;  // viewpoint coverage: the metric's when evaluated, else the stage's share
  double target_pct = 0.0;    // viewpoints.coverage_target
  // The unseen surface by reason (indexed by UnseenCause), as shares of it: the evaluation points'
  // reasons (basis "points"), or without an evaluation the viewpoint stage's units (basis "units":
  // no safe pose near it counts as clearance, occluded as occluded_everywhere).
  std::array<double, kUnseenCauses> share{};
  std::string basis = "points";
  std::vector<std::string> fixes;  // the likeliest first, each naming the setting and its value now
  double of(UnseenCause c) const { return share[static_cast<int>(c)]; }
  std::string text() const;  // one line for a warning
};

// nullopt when `coverage_pct` is within kShortfallMarginPct of the target. `unseen` is the
// evaluation's classification (nullptr when the plan was not evaluated); `config` the run's
// resolved config, in the frame its values are shown in; `extent_m` the cloud's largest extent
// (0 when unknown), for the hint that the cloud is not in metres.
std::optional<CoverageShortfall> coverage_shortfall(double coverage_pct, const ViewpointResult& viewpoints,
                                                    const UnseenReasons* unseen, const PlannerConfig& config,
                                                    double extent_m = 0.0);

}  // namespace fcplan
