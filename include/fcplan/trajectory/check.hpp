// Checks after the fact (issue 7): the trajectory sampled on a fine clock, its maxima of speed,
// acceleration, jerk and angular rates against the limits, its gimbal pitch against the camera's
// range, its distance from its corridors and its clearance from the cloud. A limit exceeded by more
// than the tolerance, or a clearance below the drone radius, becomes a violation text naming the
// limit, the time and place and the excess, for the command line to show as an error.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/trajectory/trajectory.hpp"

namespace fcplan {

struct TrajectoryChecks {
  double dt_s = 0.0;  // the sampling step the figures come from
  double max_speed_mps = 0.0, max_speed_t_s = 0.0;
  double max_acceleration_mps2 = 0.0, max_acceleration_t_s = 0.0;
  double max_jerk_mps3 = 0.0, max_jerk_t_s = 0.0;
  double max_pitch_rate_radps = 0.0, max_pitch_rate_t_s = 0.0;
  double max_yaw_rate_radps = 0.0, max_yaw_rate_t_s = 0.0;
  double min_pitch_rad = 0.0, max_pitch_rad = 0.0;
  double pitch_saturated_s = 0.0;  // time the gimbal spends saturated at a pitch bound (samples x dt)
  // Nearest cloud point over the samples (infinite when the cloud is empty).
  double min_clearance_m = std::numeric_limits<double>::infinity(), min_clearance_t_s = 0.0;
  double max_corridor_excursion_m = 0.0;  // furthest any sample is outside its piece's corridor
  // The lowest sample (infinite when the trajectory is empty).
  double min_z_m = std::numeric_limits<double>::infinity(), min_z_t_s = 0.0;
  // With a ground: how far the worst sample lies below the lowest height allowed there, the ground
  // plus the drone radius, or its corridor's floor where that is lower (the legs of a start below
  // the ground); not above 0 when none does.
  double ground_intrusion_m = -std::numeric_limits<double>::infinity(), ground_intrusion_t_s = 0.0;
  double ground_allowed_z_m = 0.0;  // the lowest height allowed at that sample
  // With an airspace: the smallest distance from a sample to a limit (core/airspace.hpp; negative
  // when one breaks it), when, and which limit; infinite without an airspace.
  double min_airspace_margin_m = std::numeric_limits<double>::infinity(), min_airspace_margin_t_s = 0.0;
  std::string airspace_limit;
};

// Samples at t = 0, dt, 2 dt, ... and the end. `corridors`/`piece_corridor` may be empty (no corridor
// figure). The clearance search skips samples that cannot beat the best distance found so far (the
// distance to the cloud is 1-Lipschitz along the path), so it stays exact at the sample points.
TrajectoryChecks check_trajectory(const Trajectory& trajectory, const KdTree& cloud, const std::vector<Aabb>& corridors,
                                  const std::vector<int>& piece_corridor, const TrajectoryStageConfig& config, double dt_s);

// The violations of `checks` (limits exceeded by more than config.trajectory.advanced.limit_tolerance, pitch
// outside the camera's range by more than that share of the bound, clearance below the drone radius,
// and with a ground, a sample within the drone radius of it outside the legs of a start that lies
// lower, and a sample closer than the drone radius to an airspace limit).
std::vector<std::string> violations_of(const TrajectoryChecks& checks, const Trajectory& trajectory,
                                       const TrajectoryStageConfig& config);

// Per piece, the factor by which its time would have to stretch for that piece to meet every limit
// alone: max(v / v_max, sqrt(a / a_max), cbrt(j / j_max), pitch rate / max, yaw rate / max) over
// samples dt apart within the piece (1 or less where it already does).
std::vector<double> piece_stretch_factors(const Trajectory& trajectory, const LimitsConfig& limits, double dt_s);

}  // namespace fcplan
