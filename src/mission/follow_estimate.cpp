// estimate_follow_flight (follow_estimate.hpp): the export's take-off, waypoints and landing
// (io/mission_home.cpp, io/mission_follow.cpp, io/mission_checks.cpp) in the vehicle model's terms.
#include "fcplan/mission/follow_estimate.hpp"

namespace fcplan::mission {

FlightEstimate estimate_follow_flight(const FollowPath& path, const TakeoffModel& takeoff, const VehicleLimits& limits) {
  const auto& w = path.waypoints;
  if (w.size() < 2) return {};
  const Vec3 start = w.front().position, end = w.back().position;
  const Vec3 home = takeoff.ground_z_m && start.z() >= *takeoff.ground_z_m ? Vec3(start.x(), start.y(), *takeoff.ground_z_m)
                                                                            : start;
  const double tol = takeoff.home_tolerance_m;
  const Vec3 rise = start - home;
  const bool takeoff_to_start = rise.head<2>().norm() <= tol && rise.z() > tol;
  const bool starts_at_home = takeoff_to_start || rise.norm() <= tol;
  const double climb_m = takeoff_to_start ? rise.z() : takeoff.takeoff_height_m;
  const Vec3 top = takeoff_to_start ? start : home + Vec3(0.0, 0.0, takeoff.takeoff_height_m);
  const double end_to_home = std::min((end - home).norm(), takeoff_to_start ? (end - start).norm() : (end - home).norm());
  const bool ends_at_home = end_to_home <= tol;

  // The start at home is the take-off's top; an end at home becomes the hover above it.
  const std::size_t n = w.size();
  const std::size_t first = starts_at_home && w.front().photo < 0 ? 1 : 0;
  const bool hover_replaces_end = ends_at_home && !takeoff_to_start && w.back().photo < 0;
  const std::size_t last = hover_replaces_end ? n - 2 : n - 1;
  std::vector<ModelWaypoint> model;
  const FollowWaypoint& lead = w[first == 0 ? 0 : first - 1];
  model.push_back({top, lead.speed_mps, true, 0.0, 0.0, w[first].yaw_rad, w[first].pitch_rad});
  for (std::size_t k = first; k <= last; ++k)
    model.push_back({w[k].position, w[k].speed_mps, false, 0.0, w[k].corner_radius_m, w[k].yaw_rad, w[k].pitch_rad});
  double descent_m = 0.0;
  if (hover_replaces_end) {
    model.push_back({home + Vec3(0.0, 0.0, takeoff.takeoff_height_m), 0.0, false, 0.0, 0.0, w.back().yaw_rad,
                     w.back().pitch_rad});
    descent_m = takeoff.takeoff_height_m;
  } else if (ends_at_home) {
    descent_m = end.z() - home.z();
  }
  return estimate_flight(model, climb_m, descent_m, limits);
}

}  // namespace fcplan::mission
