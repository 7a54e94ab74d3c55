#include "fcplan/io/mission/setpoints.hpp"

#include <Eigen/Dense>
#include <cstdio>
#include <string>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"

namespace fcplan::io {

int write_setpoints_csv(const std::filesystem::path& path, const Trajectory& trajectory, const Georeference& georef,
                        const GeoPoint& home, double rate_hz) {
  if (!(rate_hz > 0.0)) throw InputError("setpoints: the rate must be > 0 Hz");
  const NedFrame ned(home);
  const auto to_ned = [&](const Vec3& p) { return ned.ned(georef.to_geodetic(p)); };
  const std::vector<TrajectoryState> states = trajectory.sample_every(1.0 / rate_hz);
  // The plan frame's axes in NED at the start (1 m steps: the conversion is linear to 1e-7 there).
  Eigen::Matrix3d rotation;
  if (!states.empty()) {
    const Vec3 p0 = states.front().position, n0 = to_ned(p0);
    for (int k = 0; k < 3; ++k) rotation.col(k) = to_ned(p0 + Vec3::Unit(k)) - n0;
  }
  std::string out =
      "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate,pitch,north,east,down,vn,ve,vd,an,ae,ad,heading,heading_rate\n";
  out.reserve(out.size() + states.size() * 220);
  char line[512];
  for (const TrajectoryState& s : states) {
    const Vec3 n = to_ned(s.position), v = rotation * s.velocity, a = rotation * s.acceleration;
    const double heading = wrap_angle(deg2rad(georef.heading_deg(s.position, s.yaw_rad)));
    std::snprintf(line, sizeof line,
                  "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,"
                  "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f\n",
                  s.t_s, s.position.x(), s.position.y(), s.position.z(), s.velocity.x(), s.velocity.y(), s.velocity.z(),
                  s.acceleration.x(), s.acceleration.y(), s.acceleration.z(), s.yaw_rad, s.yaw_rate_radps, s.pitch_rad,
                  n.x(), n.y(), n.z(), v.x(), v.y(), v.z(), a.x(), a.y(), a.z(), heading, -s.yaw_rate_radps);
    out += line;
  }
  write_text_file(path, out);
  return static_cast<int>(states.size());
}

}  // namespace fcplan::io
