// Whether a cloud's size is one of a structure measured in metres. A file in centimetres or
// millimetres reads as a structure 100 or 1000 times too large: its plan would be derived for a
// kilometres-wide scene (distances, grids, a start far out) and run for minutes before failing.
#pragma once

#include <optional>
#include <string>

#include "fcplan/core/types.hpp"

namespace fcplan {

// What is wrong with `box` as the bounds of a structure in metres, with the --scale that would
// make it plausible; nullopt when it is plausible. A structure a drone inspects spans at most
// kUnitsMaxSpanM in its largest direction, kUnitsMaxSecondSpanM in its second largest and
// kUnitsMaxHeightM in z: a bridge or a dam can be kilometres long, but nothing inspected is
// kilometres long *and* wide (that is an area to map, not a structure to cover), and nothing
// built is a kilometre tall (the tallest building is 828 m).
inline constexpr double kUnitsMaxSpanM = 20000.0;
inline constexpr double kUnitsMaxSecondSpanM = 1000.0;
inline constexpr double kUnitsMaxHeightM = 1000.0;
std::optional<std::string> units_problem(const Aabb& box);

}  // namespace fcplan
