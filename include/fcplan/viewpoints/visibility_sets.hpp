// Which surface units a viewpoint sees: the coverage metric's "seen" (Camera frustum and range,
// occlusion by the metric's occupancy grid with the target's 26-neighbourhood excluded) tested at
// each unit's representative point, the occlusion walked from the point toward the eye (paper V-B;
// geometry/sight_walk.hpp).
// Only the coarse cells that the frustum overlaps are visited. Thread safe; batches run on all
// cores (oneTBB), one result slot per pose, so results never depend on the thread count.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/viewpoints/surface_units.hpp"
#include "fcplan/viewpoints/unit_bits.hpp"

namespace fcplan {

using UnitSet = std::vector<std::uint32_t>;  // ascending unit ids

// Camera::in_frustum for one pose, term for term (the same products summed in the same order, so
// the same answers), applied to points held as coordinate arrays.
struct FrustumTest {
  double e[3], f[3], l[3], u[3];  // eye; forward, left and up axes
  double tan_h, tan_v, range_sq;
  FrustumTest(const Camera& camera, const CameraFrame& frame, const Vec3& eye);
  // Whether the point (px, py, pz) is in view.
  bool holds(double px, double py, double pz) const {
    const double dx = px - e[0], dy = py - e[1], dz = pz - e[2];
    const double depth = dx * f[0] + dy * f[1] + dz * f[2];
    if (depth <= 0.0 || dx * dx + dy * dy + dz * dz > range_sq) return false;
    return std::fabs(dx * l[0] + dy * l[1] + dz * l[2]) <= tan_h * depth &&
           std::fabs(dx * u[0] + dy * u[1] + dz * u[2]) <= tan_v * depth;
  }
  // The points (x[i], y[i], z[i]), lo <= i < hi, in view, where [lo, hi) lies within one 64-point
  // word: bit i % 64 for point i. Four points at a time on CPUs with AVX2, in groups aligned to 4,
  // so the arrays must be readable from lo rounded down to hi rounded up to a multiple of 4
  // (PointArrays::pad_groups).
  std::uint64_t word_bits(const double* x, const double* y, const double* z, std::uint32_t lo, std::uint32_t hi) const;
};

// Points as coordinate arrays.
struct PointArrays {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
  void push_back(const Vec3& p) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
  }
  // Three points more (at the origin), so that groups of 4 from any point on are readable.
  void pad_groups() {
    for (int k = 0; k < 3; ++k) push_back(Vec3::Zero());
  }
};

class VisibilityModel {
 public:
  // `eye_clearance_m`: every eye given to the model has no cloud point within this distance (the
  // viewpoints' clearance, SafetyModel), so the lines of sight end where they enter that ball.
  VisibilityModel(const std::vector<Vec3>& points, const SurfaceUnits& units, const SparseOccupancy& occlusion,
                  const Camera& camera, double eye_clearance_m = 0.0);

  const Camera& camera() const { return camera_; }
  const SurfaceUnits& units() const { return units_; }
  const std::vector<Vec3>& points() const { return points_; }

  // The units seen from `pose`, ascending; with `skip`, units u with skip[u] set are left out
  // (not tested at all: the cost of a query falls with what is already covered).
  UnitSet visible_units(const Pose& pose, const std::vector<char>* skip = nullptr) const;
  // The units in the frustum and range of `pose` (occlusion not tested), ascending, less those
  // marked in `skip`: the units visible_units walks a line of sight to.
  UnitSet units_in_view(const Pose& pose, const std::vector<char>* skip = nullptr) const;
  // Per unit units[k], k < n: whether the segment from `eye` to its representative point is clear
  // of occluders (clear[k] = 1), the occlusion test of visible_units. Long lists are split among
  // the cores; each answer has its own slot, so the result does not depend on the thread count.
  void lines_of_sight(const Vec3& eye, const std::uint32_t* units, std::size_t n, char* clear) const;
  // The units of `live` in the frustum and range of `pose` (occlusion not tested), appended to
  // `out` as ViewWords in ascending word order: `todo` holds them, `seen` is empty. Their points
  // bound what the pose can add.
  void in_view_words(const Pose& pose, const LiveUnitBits& live, std::vector<ViewWord>& out) const;
  // Unit u's representative point.
  const Vec3& rep_point(std::uint32_t u) const { return points_[units_.rep(u)]; }
  // Whether unit u is seen from `pose`.
  bool sees_unit(const Pose& pose, std::uint32_t u) const;
  // Whether cloud point i is seen from `pose`.
  bool sees_point(const CameraFrame& frame, const Vec3& eye, std::uint32_t i) const;
  // The bounds of the frustum cut at depth = range (it holds every point in range of the camera).
  Aabb frustum_box(const CameraFrame& frame, const Vec3& eye) const;
  // visible_units of every pose, in parallel.
  std::vector<UnitSet> visible_units(const std::vector<Pose>& poses) const;

 private:
  // Calls visit(u) for every unit in the frustum and range of (frame, eye) not marked in `skip`.
  template <class Visit>
  void for_units_in_frustum(const CameraFrame& frame, const Vec3& eye, const std::vector<char>* skip,
                            Visit&& visit) const;

  // Calls visit(cell, first, last) for the coarse cells that may meet the frustum and their unit
  // ranges, in ascending order, skipping cells without units.
  template <class Visit>
  void for_cells_in_frustum(const CameraFrame& frame, const Vec3& eye, Visit&& visit) const;

  const std::vector<Vec3>& points_;
  const SurfaceUnits& units_;
  PointArrays reps_;  // per unit: its representative point
  const SparseOccupancy& occlusion_;
  Camera camera_;
  double eye_clearance_m_;
};

}  // namespace fcplan
