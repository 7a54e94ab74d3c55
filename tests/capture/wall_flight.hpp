// A flat wall flown parallel to it, for the photo-schedule tests: the wall x = 0 (|y| <= 30,
// 0 <= z <= 10, points `spacing_m` apart), flown at x = -5, z = 5 from y = -20 to y = 20 at 1 m/s
// looking at it (+x), sampled every 0.1 s; viewpoints at both ends.
#pragma once

#include <vector>

#include "fcplan/capture/photos.hpp"

namespace fcplan::test {

struct WallFlight {
  static constexpr double kDistance = 5.0;
  std::vector<Vec3> points;
  TimedFlight flight;
  explicit WallFlight(double spacing_m) {
    for (double y = -30; y <= 30.001; y += spacing_m)
      for (double z = 0; z <= 10.001; z += spacing_m) points.emplace_back(0.0, y, z);
    for (int k = 0; k <= 400; ++k) {
      const double t = 0.1 * k;
      flight.samples.push_back({t, {Vec3(-kDistance, -20.0 + t, 5.0), 0.0, 0.0}});
    }
    flight.viewpoints.push_back({0.0, flight.samples.front().pose, 0});
    flight.viewpoints.push_back({40.0, flight.samples.back().pose, 1});
  }
};

}  // namespace fcplan::test
