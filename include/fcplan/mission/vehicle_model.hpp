// How long a mission takes to fly: a point-mass model of a multicopter flying straight legs
// between waypoints, as waypoint controllers fly them (PX4's jerk-limited trajectories, ArduPilot's
// S-curves, DJI's waylines), stated so that anyone can check it (docs/flight-export.md):
//  - along a leg it speeds up to the leg's cruise speed and slows down again with acceleration up
//    to a_max and jerk up to j_max (an S-curve: a change of speed dv takes dv/a + a/j, or
//    2 sqrt(dv/j) when a is never reached; the distance is the mean speed times that time);
//  - it stops (speed 0) at the first and last waypoint and wherever the format stops; elsewhere it
//    passes the waypoint at the corner speed the turn allows: an arc tangent to both legs from the
//    corner radius before the waypoint, of radius R / tan(theta / 2) for a turn by theta, flown at
//    lateral acceleration a_max (the arc is counted at the legs' length, slightly long);
//  - a leg takes at least as long as its heading and gimbal changes at the angular rate limits;
//  - it holds where the mission holds; it takes off and lands vertically at the vertical speed.
// No wind, no controller lag: an estimate of what the mission asks for, not a simulation.
#pragma once

#include <limits>
#include <vector>

#include "fcplan/core/types.hpp"

namespace fcplan::mission {

struct VehicleLimits {
  double v_max_mps = 2.0;
  double a_max_mps2 = 1.0;
  double j_max_mps3 = std::numeric_limits<double>::infinity();  // infinite: trapezoidal speed
  double yaw_rate_max_radps = 1.0;
  double pitch_rate_max_radps = 1.0;
  double vertical_speed_mps = 2.0;  // takeoff climb and landing descent
};

struct SpeedChange {
  double time_s = 0.0;
  double distance_m = 0.0;
};
// From speed v0 to v1 (m/s, >= 0) at the limits.
SpeedChange speed_change(double v0_mps, double v1_mps, const VehicleLimits& limits);

// The fastest speed through a turn by `deflection_rad` (0 = straight on) whose arc starts
// `radius_m` before the corner (infinite for a straight line, 0 for a turn back or no radius).
double corner_speed(double deflection_rad, double radius_m, double a_max_mps2);

// A leg of `length_m` entered at v_entry, left at v_exit, cruising at most at v_cruise. The speeds
// at its ends must be reachable within it (estimate_flight makes them so).
double leg_time(double length_m, double v_entry_mps, double v_cruise_mps, double v_exit_mps,
                const VehicleLimits& limits);

struct ModelWaypoint {
  Vec3 position = Vec3::Zero();
  double speed_mps = 0.0;        // cruise speed of the leg from here to the next
  bool stop = false;             // the format stops here
  double hold_s = 0.0;           // hover here (a stop)
  double corner_radius_m = 0.0;  // the turn starts this far ahead (acceptance radius)
  double yaw_rad = 0.0;          // the heading the vehicle has here
  double pitch_rad = 0.0;        // the gimbal pitch it has here
};

struct FlightEstimate {
  double takeoff_s = 0.0;   // vertical climb from home
  double legs_s = 0.0;      // the legs between the waypoints
  double holds_s = 0.0;     // hovering at waypoints
  double landing_s = 0.0;   // vertical descent to home
  int stops = 0;            // waypoints where the vehicle comes to rest (the two ends included)
  double slowest_corner_mps = std::numeric_limits<double>::infinity();  // of the pass-through waypoints
  double total_s() const { return takeoff_s + legs_s + holds_s + landing_s; }
  double without_takeoff_landing_s() const { return legs_s + holds_s; }
};

// The flight of `waypoints` (the first and the last are stops), after a climb of `climb_m` and
// before a descent of `descent_m` (0: none).
FlightEstimate estimate_flight(const std::vector<ModelWaypoint>& waypoints, double climb_m, double descent_m,
                               const VehicleLimits& limits);

// One acceptance radius for a whole mission, for a controller that has only one (ArduPilot
// Copter's WPNAV_RADIUS): a waypoint may cut its corner by it only where the ball of that radius is
// clear (`ball_radius_m`, per waypoint); the others must stop there (`hold_s`). Of the radii
// between the smallest and the largest ball, in 5 cm steps, the one whose flight is estimated
// shortest; corners are cut by it, or by 49 % of the shorter adjacent leg where that is less.
struct SharedRadius {
  double radius_m = 0.0;
  std::vector<bool> stop;   // per waypoint: its ball is smaller than the radius
  FlightEstimate estimate;
};
SharedRadius choose_shared_radius(const std::vector<ModelWaypoint>& waypoints, const std::vector<double>& ball_radius_m,
                                  double hold_s, double climb_m, double descent_m, const VehicleLimits& limits);

}  // namespace fcplan::mission
