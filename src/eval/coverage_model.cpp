#include "fcplan/eval/coverage_model.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/sight_walk.hpp"
#include "fcplan/geometry/visibility.hpp"

namespace fcplan::eval {
namespace {

bool finite(const Pose& p) {
  return p.position.allFinite() && std::isfinite(p.pitch_rad) && std::isfinite(p.yaw_rad);
}

// The bucket edge: coarse enough that a pose visits a few thousand buckets at most, fine enough
// that a bucket meeting the frustum holds few points outside it.
double bucket_size(double voxel_m, double range_m) { return std::max(4.0 * voxel_m, range_m / 10.0); }

// Lowers `slot` to `value` when smaller (an atomic minimum: the outcome is order independent).
void atomic_min(std::atomic<int>& slot, int value) {
  int cur = slot.load(std::memory_order_relaxed);
  while (value < cur && !slot.compare_exchange_weak(cur, value, std::memory_order_relaxed)) {
  }
}

}  // namespace

CoverageModel::CoverageModel(const std::vector<Vec3>& cloud, const CameraConfig& camera, double voxel_m)
    : cloud_(cloud), camera_(camera) {
  if (cloud_.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError("evaluation cloud has " + std::to_string(cloud_.size()) + " points; at most 2^31 - 1 are supported");
  for (std::size_t i = 0; i < cloud_.size(); ++i)
    if (!cloud_[i].allFinite())
      throw InputError("evaluation cloud point " + std::to_string(i) + " has a NaN or infinite coordinate; drop such points");
  occupancy_ = SparseOccupancy::of_points(cloud_, voxel_m);
  buckets_ = VoxelGrid(bounds_of(cloud_), bucket_size(voxel_m, camera_.max_range()), 0.0);
  // Counting sort of the points by bucket (stable: ascending point index within a bucket).
  bucket_start_.assign(buckets_.size() + 1, 0);
  std::vector<std::uint32_t> bucket_of(cloud_.size());
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    bucket_of[i] = static_cast<std::uint32_t>(buckets_.linear(buckets_.index_of(cloud_[i])));
    ++bucket_start_[bucket_of[i] + 1];
  }
  std::partial_sum(bucket_start_.begin(), bucket_start_.end(), bucket_start_.begin());
  bucket_points_.resize(cloud_.size());
  std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::size_t i = 0; i < cloud_.size(); ++i) bucket_points_[fill[bucket_of[i]]++] = static_cast<std::uint32_t>(i);
}

bool CoverageModel::sees(const CameraFrame& frame, const Vec3& eye, const Vec3& point) const {
  return camera_.in_frustum(frame, eye, point) && line_of_sight_from_target(occupancy_, eye, point);
}

template <class Visit>
void CoverageModel::for_each_candidate(const CameraFrame& f, const Vec3& eye, Visit&& visit) const {
  if (cloud_.empty()) return;
  const double range = camera_.max_range();
  // Inward normals of the view pyramid: the image plane through the eye and the four side planes
  // (|left . d| <= tan_h forward . d, likewise up). A bucket is skipped when it lies wholly outside one.
  const double th = camera_.tan_half_hfov(), tv = camera_.tan_half_vfov();
  const std::array<Vec3, 5> normals = {f.forward, th * f.forward - f.left, th * f.forward + f.left,
                                       tv * f.forward - f.up, tv * f.forward + f.up};
  const double cell = buckets_.resolution();
  const Vec3 half = Vec3::Constant(cell / 2.0);
  const Index3 lo = buckets_.index_of(eye - Vec3::Constant(range)).cwiseMax(Index3::Zero());
  const Index3 hi = buckets_.index_of(eye + Vec3::Constant(range)).cwiseMin(buckets_.dims() - Index3::Ones());
  constexpr double kSlack = 1e-9;  // culling must be conservative: the exact test is per point
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Index3 b(x, y, z);
        const std::size_t k = buckets_.linear(b);
        if (bucket_start_[k] == bucket_start_[k + 1]) continue;
        const Vec3 c = buckets_.centre_of(b) - eye;
        // Sphere of the range against the box: the box's nearest point must be within range.
        const Vec3 gap = (c.cwiseAbs() - half).cwiseMax(0.0);
        if (gap.squaredNorm() > range * range + kSlack) continue;
        bool outside = false;
        for (const Vec3& n : normals)
          if (n.dot(c) + n.cwiseAbs().dot(half) < -kSlack) {
            outside = true;
            break;
          }
        if (outside) continue;
        for (std::uint32_t j = bucket_start_[k]; j < bucket_start_[k + 1]; ++j) visit(bucket_points_[j]);
      }
}

std::vector<int> CoverageModel::first_seeing_pose(const std::vector<Pose>& poses) const {
  if (poses.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError("too many poses for coverage (" + std::to_string(poses.size()) + ")");
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<std::atomic<int>> first(cloud_.size());
  for (auto& a : first) a.store(kNone, std::memory_order_relaxed);
  const auto look = [&](std::size_t k) {
    const Pose& pose = poses[k];
    if (!finite(pose)) return;
    const int id = static_cast<int>(k);
    const CameraFrame frame = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
    for_each_candidate(frame, pose.position, [&](std::uint32_t i) {
      // Skipped when an earlier pose already saw it: this pose cannot be the first.
      if (first[i].load(std::memory_order_relaxed) <= id) return;
      if (sees(frame, pose.position, cloud_[i])) atomic_min(first[i], id);
    });
  };
  // Poses in order, each to whichever core is free next: a pose skips what the poses before it
  // saw, and a trajectory's frames overlap. A plain loop over the poses would have the second core
  // start from the middle, and each half would walk again what the other had already seen.
  std::atomic<std::size_t> next{0};
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, poses.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t n = r.size(); n > 0; --n) look(next.fetch_add(1, std::memory_order_relaxed));
      },
      tbb::simple_partitioner());
  std::vector<int> out(cloud_.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int v = first[i].load(std::memory_order_relaxed);
    out[i] = v == kNone ? -1 : v;
  }
  return out;
}

std::vector<std::uint32_t> CoverageModel::visible_from(const Pose& pose, const std::vector<char>* skip) const {
  std::vector<std::uint32_t> out;
  if (!finite(pose)) return out;
  const CameraFrame frame = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
  for_each_candidate(frame, pose.position, [&](std::uint32_t i) {
    if (skip && (*skip)[i]) return;
    if (sees(frame, pose.position, cloud_[i])) out.push_back(i);
  });
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace fcplan::eval
