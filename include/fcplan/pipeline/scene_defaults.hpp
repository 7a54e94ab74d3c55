// Scale-dependent defaults that fit the scene (issue 9): when the user sets no value for a
// scale-dependent field, it is derived from the cloud's extent and point spacing, so that a plain
// `fcplan plan my_scan.pcd` works on a structure of 5 m or 200 m. The presets set every such field
// explicitly and so keep the paper's values. The camera keeps the paper's defaults unless set.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan {

// Adjusts the fields of `config` that are not in `user_keys` ("section.field") and returns one
// line per derived value saying what it was set to and why. `config` and `bounds` are in the
// planner's frame; `frame_offset` is added to positions in the lines, so that they name the
// values to set in the user's frame (the input cloud's: local + offset).
std::vector<std::string> fit_defaults_to_scene(PlannerConfig& config, const std::set<std::string>& user_keys,
                                               const Aabb& bounds, double spacing_m,
                                               const Vec3& frame_offset = Vec3::Zero());

}  // namespace fcplan
