#include "fcplan/mission/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

#include "fcplan/core/angles.hpp"

namespace fcplan::mission {
namespace {

// The largest speed, at most `cap`, that can be reached from `v0` within `length_m` (or, run
// backwards, the largest entry speed from which `v0` can still be reached): distance grows with
// the target speed, so bisection.
double reachable(double v0, double cap, double length_m, const VehicleLimits& l) {
  if (cap <= v0 || speed_change(v0, cap, l).distance_m <= length_m) return cap;
  double lo = v0, hi = cap;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (speed_change(v0, mid, l).distance_m <= length_m ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

SpeedChange speed_change(double v0, double v1, const VehicleLimits& l) {
  const double dv = std::abs(v1 - v0);
  SpeedChange c;
  if (dv == 0.0) return c;
  const double a = l.a_max_mps2, j = l.j_max_mps3;
  if (!std::isfinite(j))
    c.time_s = dv / a;
  else if (dv >= a * a / j)
    c.time_s = dv / a + a / j;  // jerk up, hold a_max, jerk down
  else
    c.time_s = 2.0 * std::sqrt(dv / j);  // a_max never reached
  // Either profile is symmetric in time about its middle, so its mean speed is (v0 + v1) / 2.
  c.distance_m = 0.5 * (v0 + v1) * c.time_s;
  return c;
}

double corner_speed(double deflection_rad, double radius_m, double a_max_mps2) {
  const double half = 0.5 * std::clamp(deflection_rad, 0.0, std::numbers::pi);
  if (half < 1e-9) return std::numeric_limits<double>::infinity();
  if (!(radius_m > 0.0) || half > 0.5 * std::numbers::pi - 1e-9) return 0.0;  // no room, or a turn back
  const double turn_radius = radius_m / std::tan(half);
  return std::sqrt(a_max_mps2 * turn_radius);
}

double leg_time(double length_m, double v0, double vc, double v1, const VehicleLimits& l) {
  if (length_m <= 0.0) return 0.0;
  vc = std::max({vc, v0, v1});
  const SpeedChange up = speed_change(v0, vc, l), down = speed_change(vc, v1, l);
  if (up.distance_m + down.distance_m <= length_m)
    return up.time_s + down.time_s + (length_m - up.distance_m - down.distance_m) / vc;
  // The cruise speed is not reached: the peak speed at which speeding up and slowing down fill the
  // leg (the distance grows with the peak).
  double lo = std::max(v0, v1), hi = vc;
  const auto fill = [&](double peak) { return speed_change(v0, peak, l).distance_m + speed_change(peak, v1, l).distance_m; };
  if (fill(lo) > length_m) return 2.0 * length_m / std::max(v0 + v1, 1e-9);  // unreachable ends: their mean
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fill(mid) <= length_m ? lo : hi) = mid;
  }
  return speed_change(v0, lo, l).time_s + speed_change(lo, v1, l).time_s +
         (length_m - fill(lo)) / std::max(lo, 1e-9);
}

FlightEstimate estimate_flight(const std::vector<ModelWaypoint>& w, double climb_m, double descent_m,
                               const VehicleLimits& l) {
  FlightEstimate e;
  e.takeoff_s = leg_time(climb_m, 0.0, l.vertical_speed_mps, 0.0, l);
  e.landing_s = leg_time(descent_m, 0.0, l.vertical_speed_mps, 0.0, l);
  const std::size_t n = w.size();
  if (n == 0) return e;
  const auto cruise = [&](std::size_t k) { return std::min(w[k].speed_mps, l.v_max_mps); };
  const auto length = [&](std::size_t k) { return (w[k + 1].position - w[k].position).norm(); };
  // The speed at each waypoint: what its turn and the legs either side allow, then what can be
  // reached from the waypoint before (forward) and what still lets the vehicle slow for the next
  // (backward).
  std::vector<double> v(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (w[k].stop || w[k].hold_s > 0.0) continue;
    const Vec3 in = w[k].position - w[k - 1].position, out = w[k + 1].position - w[k].position;
    double deflection = 0.0;
    if (in.norm() > 1e-9 && out.norm() > 1e-9)
      deflection = std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0));
    v[k] = std::min({cruise(k - 1), cruise(k), corner_speed(deflection, w[k].corner_radius_m, l.a_max_mps2)});
    e.slowest_corner_mps = std::min(e.slowest_corner_mps, v[k]);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) v[k + 1] = std::min(v[k + 1], reachable(v[k], v[k + 1], length(k), l));
  for (std::size_t k = n - 1; k > 0; --k) v[k - 1] = std::min(v[k - 1], reachable(v[k], v[k - 1], length(k - 1), l));
  for (std::size_t k = 0; k < n; ++k) {
    if (v[k] == 0.0) ++e.stops;
    e.holds_s += w[k].hold_s;
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    double t = leg_time(length(k), v[k], cruise(k), v[k + 1], l);
    t = std::max(t, std::abs(angle_diff(w[k + 1].yaw_rad, w[k].yaw_rad)) / l.yaw_rate_max_radps);
    t = std::max(t, std::abs(w[k + 1].pitch_rad - w[k].pitch_rad) / l.pitch_rate_max_radps);
    e.legs_s += t;
  }
  return e;
}

SharedRadius choose_shared_radius(const std::vector<ModelWaypoint>& waypoints, const std::vector<double>& ball,
                                  double hold_s, double climb_m, double descent_m, const VehicleLimits& limits) {
  constexpr double kStep = 0.05, kLegShare = 0.49;
  const std::size_t n = waypoints.size();
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t k = 1; k + 1 < n && k < ball.size(); ++k) {
    lo = std::min(lo, ball[k]);
    hi = std::max(hi, ball[k]);
  }
  SharedRadius best;
  best.stop.assign(n, false);
  if (!(hi > 0.0)) {
    best.estimate = estimate_flight(waypoints, climb_m, descent_m, limits);
    return best;
  }
  best.estimate.legs_s = std::numeric_limits<double>::infinity();
  const int steps = static_cast<int>(std::ceil((hi - lo) / kStep - 1e-9));
  for (int step = 0; step <= steps; ++step) {
    const double r = std::min(lo + step * kStep, hi);
    std::vector<ModelWaypoint> w = waypoints;
    std::vector<bool> stop(n, false);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double legs = kLegShare * std::min((w[k].position - w[k - 1].position).norm(),
                                               (w[k + 1].position - w[k].position).norm());
      stop[k] = k < ball.size() && ball[k] + 1e-9 < r;
      w[k].corner_radius_m = std::min(r, legs);
      if (stop[k]) {
        w[k].stop = true;
        w[k].hold_s = std::max(w[k].hold_s, hold_s);
      }
    }
    const FlightEstimate e = estimate_flight(w, climb_m, descent_m, limits);
    if (e.total_s() < best.estimate.total_s() - 1e-9) best = {r, stop, e};
  }
  return best;
}

}  // namespace fcplan::mission
