// The camera model shared by viewpoint generation and evaluation (BENCHMARK.md "Coverage metric"):
// a pinhole frustum with roll zero, a horizontal and vertical field of view, a maximum range, and
// a gimbal pitch range. The planner optimises exactly what it is judged by.
#pragma once

#include <cmath>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan {

// The camera's axes for a pose: forward (optical axis), left and up, orthonormal, roll zero.
struct CameraFrame {
  Vec3 forward, left, up;
  static CameraFrame of(double pitch_rad, double yaw_rad) {
    const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
    const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
    CameraFrame f;
    f.forward = Vec3(cp * cy, cp * sy, sp);
    f.left = Vec3(-sy, cy, 0.0);
    f.up = f.forward.cross(f.left);  // (-sp cy, -sp sy, cp)
    return f;
  }
};

class Camera {
 public:
  // The config's effective values (CameraConfig's accessors: a model must have been resolved).
  explicit Camera(const CameraConfig& c)
      : tan_h_(std::tan(deg2rad(c.hfov()) / 2.0)),
        tan_v_(std::tan(deg2rad(c.vfov()) / 2.0)),
        range_(c.range()),
        pitch_min_(deg2rad(c.pitch_min())),
        pitch_max_(deg2rad(c.pitch_max())) {}

  double max_range() const { return range_; }
  double tan_half_hfov() const { return tan_h_; }
  double tan_half_vfov() const { return tan_v_; }
  double pitch_min() const { return pitch_min_; }
  double pitch_max() const { return pitch_max_; }
  double clamp_pitch(double p) const { return std::clamp(p, pitch_min_, pitch_max_); }

  // Whether `point` lies in the frustum of a camera at `eye` with frame `f` and within range:
  // in front, within the four side planes (|left|/forward <= tan(hfov/2), likewise up), and at
  // most max_range away. Occlusion is not considered here (see geometry/visibility.hpp).
  bool in_frustum(const CameraFrame& f, const Vec3& eye, const Vec3& point) const {
    const Vec3 d = point - eye;
    const double z = d.dot(f.forward);
    if (z <= 0.0) return false;
    if (d.squaredNorm() > range_ * range_) return false;
    return std::abs(d.dot(f.left)) <= tan_h_ * z && std::abs(d.dot(f.up)) <= tan_v_ * z;
  }
  bool in_frustum(const Pose& pose, const Vec3& point) const {
    return in_frustum(CameraFrame::of(pose.pitch_rad, pose.yaw_rad), pose.position, point);
  }

 private:
  double tan_h_, tan_v_, range_, pitch_min_, pitch_max_;
};

// The pitch and yaw of a camera at `eye` looking at `target` (paper eq. 3 for n = target - eye).
inline void look_at(const Vec3& eye, const Vec3& target, double& pitch_rad, double& yaw_rad) {
  const Vec3 n = target - eye;
  const double len = n.norm();
  pitch_rad = len > 0 ? std::asin(std::clamp(n.z() / len, -1.0, 1.0)) : 0.0;
  yaw_rad = std::atan2(n.y(), n.x());
}

}  // namespace fcplan
