#include "fcplan/viewpoints/visibility_sets.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "fcplan/geometry/bidirectional_cast.hpp"

namespace fcplan {
namespace {

// The frustum's four side planes through the eye, as inward normals (inside: n . (x - eye) >= 0).
struct SidePlanes {
  Vec3 n[4];
  SidePlanes(const CameraFrame& f, double tan_h, double tan_v)
      : n{tan_h * f.forward - f.left, tan_h * f.forward + f.left, tan_v * f.forward - f.up,
          tan_v * f.forward + f.up} {}
  // False when the box lies wholly outside one plane (its most inward corner is outside).
  bool may_touch(const Vec3& eye, const Vec3& lo, const Vec3& hi) const {
    for (const Vec3& m : n) {
      const Vec3 corner(m.x() > 0 ? hi.x() : lo.x(), m.y() > 0 ? hi.y() : lo.y(), m.z() > 0 ? hi.z() : lo.z());
      if (m.dot(corner - eye) < 0.0) return false;
    }
    return true;
  }
};

double box_distance_sq(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = (lo - p).cwiseMax(p - hi).cwiseMax(Vec3::Zero());
  return d.squaredNorm();
}

}  // namespace

FrustumTest::FrustumTest(const Camera& camera, const CameraFrame& frame, const Vec3& eye)
    : tan_h(camera.tan_half_hfov()), tan_v(camera.tan_half_vfov()), range_sq(camera.max_range() * camera.max_range()) {
  for (int k = 0; k < 3; ++k) {
    e[k] = eye[k];
    f[k] = frame.forward[k];
    l[k] = frame.left[k];
    u[k] = frame.up[k];
  }
}

// An AVX2 copy chosen at load time (an ifunc) on x86-64, except under ThreadSanitizer: its
// runtime is not up yet when the loader runs the chooser, and the program dies before main.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FCPLAN_NO_TARGET_CLONES 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define FCPLAN_NO_TARGET_CLONES 1
#endif
#if defined(__x86_64__) && defined(__GNUC__) && !defined(FCPLAN_NO_TARGET_CLONES)
#define FCPLAN_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define FCPLAN_AVX2_CLONE
#endif

namespace {

// Branch-free, so that it vectorises; the weights are whole numbers, so the sum is exact in any
// order (below 2^53). On x86-64 an AVX2 copy is chosen at load time where the CPU has it (twice as
// fast here); it computes the same IEEE products and sums (AVX2 implies no fused multiply-add).
// A free function: clang takes target_clones only on a function's first declaration.
FCPLAN_AVX2_CLONE
std::uint64_t weight_in_frustum(const FrustumTest& t, const double* x, const double* y, const double* z,
                                const double* w, std::size_t n) {
  const double e0 = t.e[0], e1 = t.e[1], e2 = t.e[2], f0 = t.f[0], f1 = t.f[1], f2 = t.f[2];
  const double l0 = t.l[0], l1 = t.l[1], l2 = t.l[2], u0 = t.u[0], u1 = t.u[1], u2 = t.u[2];
  const double th = t.tan_h, tv = t.tan_v, r2 = t.range_sq;
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - e0, dy = y[i] - e1, dz = z[i] - e2;
    const double depth = dx * f0 + dy * f1 + dz * f2;
    const double dist_sq = dx * dx + dy * dy + dz * dz;
    const double side = dx * l0 + dy * l1 + dz * l2;
    const double height = dx * u0 + dy * u1 + dz * u2;
    double v = w[i];
    v = depth > 0.0 ? v : 0.0;
    v = dist_sq <= r2 ? v : 0.0;
    v = std::fabs(side) <= th * depth ? v : 0.0;
    v = std::fabs(height) <= tv * depth ? v : 0.0;
    sum += v;
  }
  return static_cast<std::uint64_t>(sum);
}

}  // namespace

std::uint64_t FrustumTest::weight_in_view(const double* x, const double* y, const double* z, const double* w,
                                          std::size_t n) const {
  return weight_in_frustum(*this, x, y, z, w, n);
}

VisibilityModel::VisibilityModel(const std::vector<Vec3>& points, const SurfaceUnits& units,
                                 const SparseOccupancy& occlusion, const Camera& camera)
    : points_(points), units_(units), occlusion_(occlusion), camera_(camera) {
  for (std::size_t u = 0; u < units_.size(); ++u) reps_.push_back(points_[units_.rep(u)]);
}

bool VisibilityModel::sees_point(const CameraFrame& frame, const Vec3& eye, std::uint32_t i) const {
  return sees_bidirectional(camera_, frame, eye, occlusion_, points_[i]);
}

bool VisibilityModel::sees_unit(const Pose& pose, std::uint32_t u) const {
  return sees_point(CameraFrame::of(pose.pitch_rad, pose.yaw_rad), pose.position, units_.rep(u));
}

Aabb VisibilityModel::frustum_box(const CameraFrame& f, const Vec3& eye) const {
  // The apex and the four far corners.
  const double range = camera_.max_range();
  Aabb box{eye, eye};
  for (int sh = -1; sh <= 1; sh += 2)
    for (int sv = -1; sv <= 1; sv += 2) {
      const Vec3 c = eye + range * (f.forward + sh * camera_.tan_half_hfov() * f.left + sv * camera_.tan_half_vfov() * f.up);
      box.min = box.min.cwiseMin(c);
      box.max = box.max.cwiseMax(c);
    }
  return box;
}

template <class Visit>
void VisibilityModel::for_cells_in_frustum(const CameraFrame& f, const Vec3& eye, Visit&& visit,
                                           const LiveUnits* live) const {
  const double range = camera_.max_range();
  const Aabb box = frustum_box(f, eye);
  Index3 clo, chi;
  if (!units_.cells_overlapping(box.min, box.max, clo, chi)) return;
  const SidePlanes planes(f, camera_.tan_half_hfov(), camera_.tan_half_vfov());
  const double cs = units_.cell_size();
  for (int z = clo.z(); z <= chi.z(); ++z)
    for (int y = clo.y(); y <= chi.y(); ++y)
      for (int x = clo.x(); x <= chi.x(); ++x) {
        const Index3 c(x, y, z);
        const std::size_t cl = units_.cell_linear(c);
        const std::uint32_t first = units_.cell_begin(cl), last = live ? first + live->live(cl) : units_.cell_end(cl);
        if (first == last) continue;
        const Vec3 bmin = units_.cell_min(c), bmax = bmin + Vec3::Constant(cs);
        if (box_distance_sq(eye, bmin, bmax) > range * range || !planes.may_touch(eye, bmin, bmax)) continue;
        visit(first, last);
      }
}

template <class Visit>
void VisibilityModel::for_units_in_frustum(const CameraFrame& f, const Vec3& eye, const std::vector<char>* skip,
                                           Visit&& visit) const {
  const FrustumTest test(camera_, f, eye);
  const double *x = reps_.x.data(), *y = reps_.y.data(), *z = reps_.z.data();
  for_cells_in_frustum(f, eye, [&](std::uint32_t first, std::uint32_t last) {
    for (std::uint32_t u = first; u < last; ++u)
      if ((!skip || !(*skip)[u]) && test.holds(x[u], y[u], z[u])) visit(u);
  });
}

UnitSet VisibilityModel::units_in_view(const Pose& pose, const std::vector<char>* skip) const {
  UnitSet in_view;
  for_units_in_frustum(CameraFrame::of(pose.pitch_rad, pose.yaw_rad), pose.position, skip,
                       [&](std::uint32_t u) { in_view.push_back(u); });
  return in_view;
}

void VisibilityModel::lines_of_sight(const Vec3& eye, const std::uint32_t* units, std::size_t n, char* clear) const {
  const auto walk = [&](std::size_t k) {
    clear[k] = line_of_sight_bidirectional(occlusion_, eye, points_[units_.rep(units[k])]) ? 1 : 0;
  };
  // Long lists are split into chunks that the other core may take: the greedy cover's first
  // evaluations after a pick walk all their units in one call (no best gain is known yet to stop
  // them early), often one or two of them in a batch of cheap bound refreshes.
  constexpr std::size_t kChunk = 48;
  if (n <= 2 * kChunk) {
    for (std::size_t k = 0; k < n; ++k) walk(k);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kChunk), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) walk(k);
  });
}

UnitSet VisibilityModel::visible_units(const Pose& pose, const std::vector<char>* skip) const {
  UnitSet seen = units_in_view(pose, skip);
  std::vector<char> clear(seen.size());
  lines_of_sight(pose.position, seen.data(), seen.size(), clear.data());
  std::size_t n = 0;
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (clear[k]) seen[n++] = seen[k];
  seen.resize(n);
  return seen;
}

UnitSet VisibilityModel::units_in_view(const Pose& pose, const LiveUnits& live) const {
  const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
  const FrustumTest test(camera_, f, pose.position);
  const WeightedPoints& s = live.slots();
  UnitSet in_view;
  for_cells_in_frustum(
      f, pose.position,
      [&](std::uint32_t first, std::uint32_t last) {
        for (std::uint32_t k = first; k < last; ++k)
          if (test.holds(s.x[k], s.y[k], s.z[k])) in_view.push_back(live.unit(k));
      },
      &live);
  return in_view;
}

std::uint64_t VisibilityModel::frustum_weight(const Pose& pose, const LiveUnits& live) const {
  const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
  const FrustumTest test(camera_, f, pose.position);
  std::uint64_t sum = 0;
  for_cells_in_frustum(
      f, pose.position,
      [&](std::uint32_t first, std::uint32_t last) { sum += live.slots().weight_in_view(test, first, last); }, &live);
  return sum;
}

LiveUnits::LiveUnits(const VisibilityModel& visibility) : units_(visibility.units()) {
  const std::size_t cells = static_cast<std::size_t>(units_.cell_dims().prod());
  live_.resize(cells);
  cell_of_.resize(units_.size());
  for (std::size_t c = 0; c < cells; ++c) {
    live_[c] = units_.cell_end(c) - units_.cell_begin(c);
    for (std::uint32_t u = units_.cell_begin(c); u < units_.cell_end(c); ++u) cell_of_[u] = static_cast<std::uint32_t>(c);
  }
  for (std::uint32_t u = 0; u < units_.size(); ++u) {
    slots_.push_back(visibility.rep_point(u), units_.weight(u));
    unit_.push_back(u);
  }
  gone_.assign(units_.size(), 0);
}

void LiveUnits::remove(const UnitSet& gone) {
  touched_.clear();
  for (std::uint32_t u : gone) {
    gone_[u] = 1;
    touched_.push_back(cell_of_[u]);
  }
  std::sort(touched_.begin(), touched_.end());
  touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
  for (const std::size_t c : touched_) {  // stable: the live units keep their order
    const std::uint32_t first = units_.cell_begin(c), last = first + live_[c];
    std::uint32_t kept = first;
    for (std::uint32_t k = first; k < last; ++k) {
      if (gone_[unit_[k]]) continue;
      if (kept != k) {
        slots_.x[kept] = slots_.x[k];
        slots_.y[kept] = slots_.y[k];
        slots_.z[kept] = slots_.z[k];
        slots_.w[kept] = slots_.w[k];
        unit_[kept] = unit_[k];
      }
      ++kept;
    }
    live_[c] = kept - first;
  }
}

std::vector<UnitSet> VisibilityModel::visible_units(const std::vector<Pose>& poses) const {
  std::vector<UnitSet> out(poses.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 4), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = visible_units(poses[i]);
  });
  return out;
}

}  // namespace fcplan
