// Value types that flow between the stages of the pipeline (paper Fig. 2).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fcplan {

using Vec3 = Eigen::Vector3d;

// A surface point cloud in metres, in the planner's local frame.
// `offset_m` is added to a local point to get back the input frame. Readers recentre clouds whose
// coordinates are large (georeferenced) so that float precision is kept; planning happens locally.
struct SurfaceCloud {
  std::vector<Vec3> points;
  Vec3 offset_m = Vec3::Zero();
};

// A 5-DoF camera pose (BENCHMARK.md "Pose convention"): the camera looks along
// (cos(pitch) cos(yaw), cos(pitch) sin(yaw), sin(pitch)); yaw counter-clockwise from +x, pitch up > 0.
struct Pose {
  Vec3 position = Vec3::Zero();
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

// A pose along a trajectory.
struct TimedPose {
  double t_s = 0.0;
  Pose pose;
};

// Axis-aligned bounds.
struct Aabb {
  Vec3 min = Vec3::Constant(0.0);
  Vec3 max = Vec3::Constant(0.0);
  Vec3 extent() const { return max - min; }
};

// Bounds of a set of points (all zero for an empty set).
Aabb bounds_of(const std::vector<Vec3>& points);

// The local frame's lattice, 2^-28 m (3.7 nm). The cloud readers round local coordinates to it,
// and the config's positions are rounded to it on their way into the local frame: one cloud and
// config given in two frames (near the origin, and in UTM) then hold bit-identical local values,
// and plan alike (io/cloud_io.hpp). Scaling by a power of two is exact; the rounding is the one
// inexact step.
inline constexpr double kLocalLatticeM = 1.0 / 268435456.0;
inline double on_local_lattice(double v) { return std::round(v / kLocalLatticeM) * kLocalLatticeM; }
inline Vec3 on_local_lattice(const Vec3& p) {
  return {on_local_lattice(p.x()), on_local_lattice(p.y()), on_local_lattice(p.z())};
}

}  // namespace fcplan
