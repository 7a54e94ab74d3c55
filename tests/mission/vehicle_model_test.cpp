// The vehicle model against answers worked out by hand (mission/vehicle_model.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fcplan/mission/vehicle_model.hpp"

namespace fcplan {
namespace {

using mission::ModelWaypoint;
using mission::VehicleLimits;

VehicleLimits trapezoid(double v = 2.0, double a = 1.0) {
  VehicleLimits l;
  l.v_max_mps = v;
  l.a_max_mps2 = a;
  l.vertical_speed_mps = v;
  return l;  // infinite jerk
}

ModelWaypoint at(double x, double y, double speed = 2.0, double radius = 0.0) {
  ModelWaypoint w;
  w.position = Vec3(x, y, 0);
  w.speed_mps = speed;
  w.corner_radius_m = radius;
  return w;
}

TEST(VehicleModel, StraightLegFromRestToRestTakesLOverVPlusVOverA) {
  for (const auto& [L, v, a] : {std::tuple{20.0, 2.0, 1.0}, {100.0, 5.0, 2.0}, {4.0, 2.0, 1.0}}) {
    const auto l = trapezoid(v, a);
    const auto e = mission::estimate_flight({at(0, 0, v), at(L, 0, v)}, 0.0, 0.0, l);
    EXPECT_NEAR(e.legs_s, L / v + v / a, 1e-9) << L << " " << v << " " << a;
    EXPECT_EQ(e.stops, 2);
  }
  // Too short to reach the cruise speed: up and down at a, 2 sqrt(L / a).
  EXPECT_NEAR(mission::leg_time(1.0, 0.0, 2.0, 0.0, trapezoid()), 2.0, 1e-9);
}

TEST(VehicleModel, RightAngleCornerSlowsToTheSpeedItsRadiusAllows) {
  // Two 20 m legs at right angles, turning 1 m before the corner: the arc tangent to both legs
  // there has radius 1 m / tan(45 deg) = 1 m, flown at sqrt(a r) = 1 m/s. Each leg: 0 -> 2 m/s
  // (2 s, 2 m), 2 -> 1 m/s (1 s, 1.5 m), 16.5 m at 2 m/s (8.25 s): 11.25 s; both 22.5 s.
  const auto l = trapezoid();
  EXPECT_NEAR(mission::corner_speed(std::numbers::pi / 2, 1.0, 1.0), 1.0, 1e-12);
  const auto e = mission::estimate_flight({at(0, 0), at(20, 0, 2.0, 1.0), at(20, 20)}, 0.0, 0.0, l);
  EXPECT_NEAR(e.legs_s, 22.5, 1e-9);
  EXPECT_NEAR(e.slowest_corner_mps, 1.0, 1e-12);
  // Straight on it does not slow at all: 40 m rest to rest; a stop there is two rest-to-rest legs.
  EXPECT_NEAR(mission::estimate_flight({at(0, 0), at(20, 0, 2.0, 1.0), at(40, 0)}, 0, 0, l).legs_s, 22.0, 1e-9);
  auto stop = at(20, 0, 2.0, 1.0);
  stop.stop = true;
  EXPECT_NEAR(mission::estimate_flight({at(0, 0), stop, at(20, 20)}, 0, 0, l).legs_s, 24.0, 1e-9);
  // A turn back, or no radius at all, stops.
  EXPECT_EQ(mission::corner_speed(std::numbers::pi, 1.0, 1.0), 0.0);
  EXPECT_EQ(mission::corner_speed(0.3, 0.0, 1.0), 0.0);
}

TEST(VehicleModel, JerkLimitedSpeedChanges) {
  VehicleLimits l = trapezoid();
  l.j_max_mps3 = 0.5;
  // dv = 2 >= a^2 / j = 2: dv / a + a / j = 4 s, at the mean speed 1 m/s: 4 m.
  auto c = mission::speed_change(0.0, 2.0, l);
  EXPECT_NEAR(c.time_s, 4.0, 1e-12);
  EXPECT_NEAR(c.distance_m, 4.0, 1e-12);
  // dv = 0.5 < 2: a_max is never reached, 2 sqrt(dv / j) = 2 s.
  c = mission::speed_change(2.0, 1.5, l);
  EXPECT_NEAR(c.time_s, 2.0, 1e-12);
  EXPECT_NEAR(c.distance_m, 3.5, 1e-12);
  // Rest to rest over 20 m at 2 m/s: 4 + 4 s speeding up and down, 12 m at 2 m/s.
  EXPECT_NEAR(mission::leg_time(20.0, 0.0, 2.0, 0.0, l), 14.0, 1e-9);
}

TEST(VehicleModel, TurnsHoldsTakeoffAndLanding) {
  const auto l = trapezoid();
  // A 2 m leg with a 3 rad heading change at 1 rad/s takes 3 s, not 2 sqrt(2) s.
  auto a = at(0, 0), b = at(2, 0);
  b.yaw_rad = 3.0;
  EXPECT_NEAR(mission::estimate_flight({a, b}, 0, 0, l).legs_s, 3.0, 1e-9);
  b.yaw_rad = 0.0;
  b.pitch_rad = -1.5;  // the gimbal's 1.5 rad at 1 rad/s: 1.5 s < 2 sqrt(2)
  EXPECT_NEAR(mission::estimate_flight({a, b}, 0, 0, l).legs_s, 2.0 * std::sqrt(2.0), 1e-9);
  // A hold is a stop and adds its time; the climb and the descent are rest-to-rest legs.
  auto mid = at(10, 0);
  mid.hold_s = 1.5;
  const auto e = mission::estimate_flight({at(0, 0), mid, at(20, 0)}, 4.0, 6.0, l);
  EXPECT_NEAR(e.holds_s, 1.5, 1e-12);
  EXPECT_NEAR(e.legs_s, 2 * (10.0 / 2 + 2), 1e-9);
  EXPECT_NEAR(e.takeoff_s, 4.0 / 2 + 2, 1e-9);
  EXPECT_NEAR(e.landing_s, 6.0 / 2 + 2, 1e-9);
  EXPECT_NEAR(e.total_s(), e.takeoff_s + e.legs_s + e.holds_s + e.landing_s, 1e-12);
  EXPECT_EQ(e.stops, 3);
}

TEST(VehicleModel, ShortLegsBetweenFastCornersCannotReachTheirSpeed) {
  // Corners that would allow 2 m/s, 1 m apart, after a start from rest: the speed at each is what
  // the distance from rest allows, v^2 = 2 a s, until 2 m/s.
  const auto l = trapezoid();
  std::vector<ModelWaypoint> w;
  for (int k = 0; k <= 6; ++k) w.push_back(at(k, 0, 2.0, 0.4));
  const auto e = mission::estimate_flight(w, 0, 0, l);
  EXPECT_NEAR(e.legs_s, 6.0 / 2 + 2, 1e-6);  // the same as one 6 m leg
}

}  // namespace
}  // namespace fcplan

namespace fcplan {
namespace {

TEST(VehicleModel, OneSharedRadiusStopsWhereItsBallIsNotClear) {
  // A zigzag of right-angle corners 20 m apart, each clear for 2 m but one clear for 0.2 m only.
  // Cutting every corner by 0.2 m (1 m/s... sqrt(0.2) m/s) costs more than stopping at that one
  // corner (a 1 s hold) and cutting the others by 2 m.
  const auto l = trapezoid();
  std::vector<ModelWaypoint> w;
  std::vector<double> ball;
  for (int k = 0; k <= 8; ++k) {
    w.push_back(at(20.0 * ((k + 1) / 2), 20.0 * (k / 2), 2.0, 0.0));
    ball.push_back(k == 0 || k == 8 ? 0.0 : k == 4 ? 0.2 : 2.0);
  }
  const auto shared = mission::choose_shared_radius(w, ball, 1.0, 0.0, 0.0, l);
  EXPECT_NEAR(shared.radius_m, 2.0, 1e-9);
  for (int k = 0; k <= 8; ++k) EXPECT_EQ(shared.stop[k], k == 4) << k;
  // Its estimate is that of the mission so configured.
  auto configured = w;
  for (int k = 1; k < 8; ++k) configured[k].corner_radius_m = 2.0;
  configured[4].stop = true;
  configured[4].hold_s = 1.0;
  EXPECT_NEAR(shared.estimate.total_s(), mission::estimate_flight(configured, 0, 0, l).total_s(), 1e-9);
  EXPECT_NEAR(shared.estimate.holds_s, 1.0, 1e-12);
  // With every ball clear, no stop.
  ball[4] = 2.0;
  const auto clear = mission::choose_shared_radius(w, ball, 1.0, 0.0, 0.0, l);
  EXPECT_NEAR(clear.radius_m, 2.0, 1e-9);
  EXPECT_EQ(std::count(clear.stop.begin(), clear.stop.end(), true), 0);
}

}  // namespace
}  // namespace fcplan
