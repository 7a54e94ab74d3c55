// estimate_follow_flight (issue 22): a follow path out and back, with a ground below the start
// (the take-off climbs to the start) and without one (it climbs takeoff_height_m above the start
// and hovers there before landing), timed by hand with trapezoidal speed (no jerk limit).
#include <gtest/gtest.h>

#include <cmath>

#include "fcplan/mission/follow_estimate.hpp"

namespace fcplan::mission {
namespace {

FollowPath out_and_back() {
  FollowPath p;
  for (const double x : {0.0, 20.0, 0.0}) {
    FollowWaypoint w;
    w.position = Vec3(x, 0.0, 5.0);
    w.speed_mps = 2.0;
    p.waypoints.push_back(w);
  }
  return p;
}

VehicleLimits trapezoid() {
  VehicleLimits l;
  l.v_max_mps = 2.0;
  l.a_max_mps2 = 1.0;
  l.vertical_speed_mps = 2.0;
  return l;
}

TEST(FollowEstimate, AGroundBelowTheStartIsWhereItTakesOffAndLands) {
  TakeoffModel t;
  t.ground_z_m = 0.0;
  const FlightEstimate e = estimate_follow_flight(out_and_back(), t, trapezoid());
  // 5 m up and down: 2 s to 2 m/s over 2 m, 1 m at 2 m/s, 2 s to rest: 4.5 s each way.
  EXPECT_NEAR(e.takeoff_s, 4.5, 1e-6);
  EXPECT_NEAR(e.landing_s, 4.5, 1e-6);
  // 20 m out, a turn back (a stop), 20 m back: 2 + 8 + 2 s each.
  EXPECT_NEAR(e.legs_s, 24.0, 1e-6);
  EXPECT_EQ(e.stops, 3);
  EXPECT_NEAR(e.total_s(), 33.0, 1e-6);
}

TEST(FollowEstimate, WithoutAGroundItClimbsTheTakeoffHeightAndHoversBeforeLanding) {
  TakeoffModel t;
  t.takeoff_height_m = 2.5;
  const FlightEstimate e = estimate_follow_flight(out_and_back(), t, trapezoid());
  // 2.5 m never reaches 2 m/s: up to sqrt(2.5) m/s and down again, 2 sqrt(2.5) s.
  EXPECT_NEAR(e.takeoff_s, 2.0 * std::sqrt(2.5), 1e-6);
  EXPECT_NEAR(e.landing_s, 2.0 * std::sqrt(2.5), 1e-6);
  // From 2.5 m above the start out to the far point and back to the hover 2.5 m above it.
  const double leg = std::hypot(20.0, 2.5);
  EXPECT_NEAR(e.legs_s, 2.0 * (2.0 + 2.0 + (leg - 4.0) / 2.0), 1e-6);
}

}  // namespace
}  // namespace fcplan::mission
