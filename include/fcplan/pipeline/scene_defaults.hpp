// Scale-dependent values that fit the scene (issue 9): a value the user left unset (std::nullopt)
// is derived from the cloud's extent and point spacing, so that a plain `fcplan plan my_scan.pcd`
// works on a structure of 5 m or 200 m. The presets set every such field explicitly and so keep
// the paper's values. The camera keeps the paper's defaults unless set.
#pragma once

#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/derived_value.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/pipeline/frame.hpp"

namespace fcplan {

// Sets every unset scene-dependent field of `config` and returns one entry per value set.
// `config` and `bounds` are in the local frame; the entries name values in the input frame
// (`frame`), the values to set there to plan the same again.
std::vector<DerivedValue> fit_defaults_to_scene(PlannerConfig& config, const Aabb& bounds, double spacing_m,
                                                const LocalFrame& frame = {});

// eval.voxel_m alone, when unset (the metric's 0.2 m unless a dense grid of `bounds` would not fit
// in memory): for an evaluation without a plan.
std::vector<DerivedValue> fit_eval_to_scene(EvalConfig& eval, const Aabb& bounds);

}  // namespace fcplan
