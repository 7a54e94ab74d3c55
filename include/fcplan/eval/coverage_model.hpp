// The fast path of the coverage metric (BENCHMARK.md "Coverage metric"): which cloud points a set
// of poses sees, with exactly the shared visibility model of geometry/visibility.hpp
// (Camera::in_frustum + line_of_sight on the occupancy grid), only faster than asking `sees` for
// every point and pose:
//  - frustum culling: the points are bucketed in a coarse grid; a pose looks only at the buckets
//    whose box meets its view pyramid (four side planes, the image plane through the eye, the range);
//  - occlusion: one walk per surviving point, from the point toward the eye, stopping at the first
//    occluder, over the occupancy stored as bit bricks (SparseOccupancy, the same voxels as
//    occupancy_grid), jumping the free boxes between them (geometry/sight_walk.hpp);
//  - already-seen points are skipped: a pose tests a point only when no earlier pose has seen it;
//  - the poses are spread over cores with oneTBB. The per-point result (the first pose that sees the
//    point) is an atomic minimum, so it is exactly the same for any thread count or schedule.
// Built once per cloud and camera; the queries are const and thread safe.
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan::eval {

class CoverageModel {
 public:
  // `voxel_m`: the occlusion grid (eval.voxel_m, 0.2 m in the benchmark). Throws InputError for a
  // cloud point with a NaN or infinite coordinate.
  CoverageModel(const std::vector<Vec3>& cloud, const CameraConfig& camera, double voxel_m);

  std::size_t size() const { return cloud_.size(); }
  const std::vector<Vec3>& points() const { return cloud_; }
  const Camera& camera() const { return camera_; }

  // Per cloud point, the index of the first of `poses` (in the given order) that sees it, or -1.
  // Poses with a non-finite field see nothing.
  std::vector<int> first_seeing_pose(const std::vector<Pose>& poses) const;

  // The indices (into the cloud, ascending) of the points that `pose` sees.
  // With `skip`, the points marked in it are left out (not tested).
  std::vector<std::uint32_t> visible_from(const Pose& pose, const std::vector<char>* skip = nullptr) const;
  // Whether the camera at `eye` with axes `frame` sees cloud point i (the test visible_from makes
  // of each point in its view).
  bool sees_point(const CameraFrame& frame, const Vec3& eye, std::uint32_t i) const { return sees(frame, eye, cloud_[i]); }

 private:
  // The metric's "seen" (geometry/visibility.hpp sees) on the model's occupancy.
  bool sees(const CameraFrame& frame, const Vec3& eye, const Vec3& point) const;
  // Calls visit(point index) for each point that may be in the pose's frustum (bucket culling).
  template <class Visit> void for_each_candidate(const CameraFrame& frame, const Vec3& eye, Visit&& visit) const;

  std::vector<Vec3> cloud_;
  Camera camera_;
  SparseOccupancy occupancy_;
  // Buckets: a coarse grid (the geometry only) and, per bucket, its points in CSR order.
  VoxelGrid buckets_;
  std::vector<std::uint32_t> bucket_start_;  // size = buckets + 1
  std::vector<std::uint32_t> bucket_points_;
};

}  // namespace fcplan::eval
