// setpoints.csv: the trajectory for offboard flight (PX4 offboard or MAVROS, ArduPilot guided),
// evaluated from its polynomial pieces (trajectory_pieces.json, not resampled from trajectory.csv)
// at a fixed rate, in the plan frame and as local NED relative to home:
//   t                                   s since the trajectory's start
//   x,y,z vx,vy,vz ax,ay,az             plan frame (m, m/s, m/s^2)
//   yaw,yaw_rate                        plan frame, counter-clockwise from +x (rad, unwrapped; rad/s)
//   pitch                               gimbal pitch, up > 0 (rad), saturated at the gimbal's range
//   north,east,down vn,ve,vd an,ae,ad   local NED at home (m, m/s, m/s^2)
//   heading,heading_rate                NED yaw: clockwise from true north (rad in (-pi, pi]; rad/s)
// Positions go through the geodetic conversion (GeographicLib); velocities and accelerations are
// turned by the plan frame's rotation to NED at home (the frames turn against each other by well
// under a milliradian across a site of a few hundred metres).
#pragma once

#include <filesystem>

#include "fcplan/io/mission/georeference.hpp"
#include "fcplan/trajectory/trajectory.hpp"

namespace fcplan::io {

// Writes every 1 / rate_hz s from 0 to the trajectory's end (and the end itself); returns the rows.
int write_setpoints_csv(const std::filesystem::path& path, const Trajectory& trajectory, const Georeference& georef,
                        const GeoPoint& home, double rate_hz = 20.0);

}  // namespace fcplan::io
