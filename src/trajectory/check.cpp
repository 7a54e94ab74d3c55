#include "fcplan/trajectory/check.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/trajectory/corridor.hpp"

namespace fcplan {
namespace {

void keep_max(double value, double t, double& best, double& best_t) {
  if (value > best) {
    best = value;
    best_t = t;
  }
}

std::string exceeded(const char* what, double value, const char* unit, double t, const Vec3& at, double limit,
                     const char* limit_name) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << what << " limit exceeded: " << value << " " << unit << " at t = " << std::setprecision(2) << t << " s near ("
    << at.x() << ", " << at.y() << ", " << at.z() << "), " << std::setprecision(1) << 100.0 * (value / limit - 1.0)
    << " % over " << limit_name << " = " << std::setprecision(3) << limit << " " << unit;
  return s.str();
}

}  // namespace

TrajectoryChecks check_trajectory(const Trajectory& trajectory, const KdTree& cloud, const std::vector<Aabb>& corridors,
                                  const std::vector<int>& piece_corridor, const TrajectoryStageConfig& config, double dt_s) {
  TrajectoryChecks out;
  out.dt_s = dt_s;
  if (trajectory.empty()) return out;
  const std::vector<TrajectoryState> states = trajectory.sample_every(dt_s);
  // With a ground, no sample may come within the drone radius of it, except in a corridor that
  // reaches lower (a leg of a start below the ground), less the optimiser's slack at its faces.
  const double above_ground_z = config.scene.ground_z_m.value_or(0.0) + config.scene.drone_radius_m;
  constexpr double kCorridorSlack = 0.05;
  out.min_pitch_rad = out.max_pitch_rad = states.front().pitch_rad;
  double skip_m = 0.0;  // path length that can pass before the clearance could beat the best found
  for (std::size_t k = 0; k < states.size(); ++k) {
    const TrajectoryState& s = states[k];
    keep_max(s.velocity.norm(), s.t_s, out.max_speed_mps, out.max_speed_t_s);
    keep_max(s.acceleration.norm(), s.t_s, out.max_acceleration_mps2, out.max_acceleration_t_s);
    keep_max(s.jerk.norm(), s.t_s, out.max_jerk_mps3, out.max_jerk_t_s);
    keep_max(std::abs(s.pitch_rate_radps), s.t_s, out.max_pitch_rate_radps, out.max_pitch_rate_t_s);
    keep_max(std::abs(s.yaw_rate_radps), s.t_s, out.max_yaw_rate_radps, out.max_yaw_rate_t_s);
    out.min_pitch_rad = std::min(out.min_pitch_rad, s.pitch_rad);
    out.max_pitch_rad = std::max(out.max_pitch_rad, s.pitch_rad);
    if (s.pitch_saturated) out.pitch_saturated_s += dt_s;
    if (s.position.z() < out.min_z_m) {
      out.min_z_m = s.position.z();
      out.min_z_t_s = s.t_s;
    }
    double allowed = above_ground_z;
    if (!piece_corridor.empty()) {
      const std::size_t piece = trajectory.piece_at(s.t_s);
      const Aabb& box = corridors[static_cast<std::size_t>(piece_corridor[piece])];
      out.max_corridor_excursion_m = std::max(out.max_corridor_excursion_m, box_excursion(box, s.position));
      allowed = std::min(allowed, box.min.z() - kCorridorSlack);
    }
    if (config.scene.ground() && allowed - s.position.z() > out.ground_intrusion_m) {
      out.ground_intrusion_m = allowed - s.position.z();
      out.ground_intrusion_t_s = s.t_s;
      out.ground_allowed_z_m = allowed;
    }
    if (!config.airspace.empty()) {
      const double m = airspace_margin_m(config.airspace, s.position, config.scene.start_m.value_or(Vec3::Zero()).z());
      if (m < out.min_airspace_margin_m) {
        out.min_airspace_margin_m = m;
        out.min_airspace_margin_t_s = s.t_s;
      }
    }
    if (cloud.empty()) continue;
    if (k > 0) skip_m -= (s.position - states[k - 1].position).norm();
    if (k > 0 && skip_m > 0.0) continue;
    const double d = std::sqrt(cloud.nearest(s.position).distance_sq);
    if (d < out.min_clearance_m) {
      out.min_clearance_m = d;
      out.min_clearance_t_s = s.t_s;
    }
    skip_m = d - out.min_clearance_m;
  }
  if (std::isfinite(out.min_airspace_margin_m))
    airspace_margin_m(config.airspace, trajectory.sample(out.min_airspace_margin_t_s).position,
                      config.scene.start_m.value_or(Vec3::Zero()).z(), &out.airspace_limit);
  return out;
}

std::vector<std::string> violations_of(const TrajectoryChecks& c, const Trajectory& trajectory,
                                       const TrajectoryStageConfig& config) {
  std::vector<std::string> out;
  if (trajectory.empty()) return out;
  const LimitsConfig& l = config.limits;
  const double over = 1.0 + config.trajectory.advanced.limit_tolerance;
  auto at = [&](double t) { return trajectory.sample(t).position; };
  if (c.max_speed_mps > over * l.v_max_mps)
    out.push_back(exceeded("speed", c.max_speed_mps, "m/s", c.max_speed_t_s, at(c.max_speed_t_s), l.v_max_mps,
                           "limits.v_max_mps"));
  if (c.max_acceleration_mps2 > over * l.a_max_mps2)
    out.push_back(exceeded("acceleration", c.max_acceleration_mps2, "m/s^2", c.max_acceleration_t_s,
                           at(c.max_acceleration_t_s), l.a_max_mps2, "limits.a_max_mps2"));
  if (c.max_jerk_mps3 > over * l.j_max_mps3)
    out.push_back(exceeded("jerk", c.max_jerk_mps3, "m/s^3", c.max_jerk_t_s, at(c.max_jerk_t_s), l.j_max_mps3,
                           "limits.j_max_mps3"));
  if (c.max_pitch_rate_radps > over * l.pitch_rate_max_radps)
    out.push_back(exceeded("pitch rate", c.max_pitch_rate_radps, "rad/s", c.max_pitch_rate_t_s,
                           at(c.max_pitch_rate_t_s), l.pitch_rate_max_radps, "limits.pitch_rate_max_radps"));
  if (c.max_yaw_rate_radps > over * l.yaw_rate_max_radps)
    out.push_back(exceeded("yaw rate", c.max_yaw_rate_radps, "rad/s", c.max_yaw_rate_t_s, at(c.max_yaw_rate_t_s),
                           l.yaw_rate_max_radps, "limits.yaw_rate_max_radps"));
  const double lo = deg2rad(config.camera.pitch_min()), hi = deg2rad(config.camera.pitch_max());
  const double slack = config.trajectory.advanced.limit_tolerance * std::max(std::abs(lo), std::abs(hi));
  if (c.min_pitch_rad < lo - slack || c.max_pitch_rad > hi + slack) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "gimbal pitch leaves its range: " << rad2deg(c.min_pitch_rad) << " .. " << rad2deg(c.max_pitch_rad)
      << " deg against camera.pitch_min_deg .. camera.pitch_max_deg = " << config.camera.pitch_min() << " .. "
      << config.camera.pitch_max() << " deg";
    out.push_back(s.str());
  }
  if (c.min_clearance_m < config.scene.drone_radius_m) {
    const Vec3 p = at(c.min_clearance_t_s);
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(3);
    s << "clearance below the drone radius: " << c.min_clearance_m << " m from the cloud at t = "
      << std::setprecision(2) << c.min_clearance_t_s << " s near (" << p.x() << ", " << p.y() << ", " << p.z()
      << "), scene.drone_radius_m = " << std::setprecision(3) << config.scene.drone_radius_m << " m";
    out.push_back(s.str());
  }
  const SceneConfig& scene = config.scene;
  if (scene.ground() && c.ground_intrusion_m > 0.0) {
    const Vec3 p = at(c.ground_intrusion_t_s);
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(3);
    s << "the flight goes too low: " << p.z() - *scene.ground_z_m << " m above scene.ground_z_m at t = "
      << std::setprecision(2) << c.ground_intrusion_t_s << " s near (" << p.x() << ", " << p.y() << ", " << p.z()
      << "), " << std::setprecision(3) << c.ground_intrusion_m << " m below the lowest allowed there ("
      << c.ground_allowed_z_m - *scene.ground_z_m << " m: scene.drone_radius_m, or lower on the legs of a start below the ground)";
    out.push_back(s.str());
  }
  if (c.min_airspace_margin_m < scene.drone_radius_m) {
    const Vec3 p = at(c.min_airspace_margin_t_s);
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(3);
    s << "the flight breaks the airspace: " << (c.min_airspace_margin_m < 0.0 ? "it is " : "it comes within ")
      << std::abs(c.min_airspace_margin_m) << " m " << (c.min_airspace_margin_m < 0.0 ? "inside " : "of ")
      << c.airspace_limit << " at t = " << std::setprecision(2) << c.min_airspace_margin_t_s << " s near ("
      << p.x() << ", " << p.y() << ", " << p.z() << "); it must keep scene.drone_radius_m = " << std::setprecision(3)
      << scene.drone_radius_m << " m from every limit";
    out.push_back(s.str());
  }
  return out;
}

std::vector<double> piece_stretch_factors(const Trajectory& trajectory, const LimitsConfig& limits, double dt_s) {
  std::vector<double> out(trajectory.pieces().size(), 0.0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double duration = trajectory.pieces()[i].duration_s;
    const int n = std::max(2, static_cast<int>(std::ceil(duration / dt_s)));
    double f = 0.0;
    for (int k = 0; k <= n; ++k) {
      const TrajectoryState s = trajectory.sample_piece(i, duration * k / n);
      f = std::max({f, s.velocity.norm() / limits.v_max_mps, std::sqrt(s.acceleration.norm() / limits.a_max_mps2),
                    std::cbrt(s.jerk.norm() / limits.j_max_mps3),
                    std::abs(s.pitch_rate_radps) / limits.pitch_rate_max_radps,
                    std::abs(s.yaw_rate_radps) / limits.yaw_rate_max_radps});
    }
    out[i] = f;
  }
  return out;
}

}  // namespace fcplan
