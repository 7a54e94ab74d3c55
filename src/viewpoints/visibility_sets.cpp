#include "fcplan/viewpoints/visibility_sets.hpp"

#include <algorithm>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "fcplan/geometry/sight_walk.hpp"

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

namespace {

using FrustumBits = std::uint64_t (*)(const FrustumTest&, const double*, const double*, const double*, std::uint32_t,
                                      std::uint32_t);

std::uint64_t frustum_bits_scalar(const FrustumTest& t, const double* x, const double* y, const double* z,
                                  std::uint32_t lo, std::uint32_t hi) {
  std::uint64_t bits = 0;
  for (std::uint32_t i = lo; i < hi; ++i) bits |= static_cast<std::uint64_t>(t.holds(x[i], y[i], z[i])) << (i & 63);
  return bits;
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) inline __m256d dot_avx2(__m256d a, __m256d b, __m256d c, __m256d p, __m256d q,
                                                        __m256d r) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, p), _mm256_mul_pd(b, q)), _mm256_mul_pd(c, r));
}

// Four points at a time, in groups aligned to multiples of 4 (so a group never straddles two
// words), the bits outside [lo, hi) masked off after: the same IEEE products and sums as
// FrustumTest::holds, in the same order (AVX2 without fused multiply-add), so the same answers.
__attribute__((target("avx2"))) std::uint64_t frustum_bits_avx2(const FrustumTest& t, const double* x, const double* y,
                                                                const double* z, std::uint32_t lo, std::uint32_t hi) {
  const __m256d e0 = _mm256_set1_pd(t.e[0]), e1 = _mm256_set1_pd(t.e[1]), e2 = _mm256_set1_pd(t.e[2]);
  const __m256d f0 = _mm256_set1_pd(t.f[0]), f1 = _mm256_set1_pd(t.f[1]), f2 = _mm256_set1_pd(t.f[2]);
  const __m256d l0 = _mm256_set1_pd(t.l[0]), l1 = _mm256_set1_pd(t.l[1]), l2 = _mm256_set1_pd(t.l[2]);
  const __m256d u0 = _mm256_set1_pd(t.u[0]), u1 = _mm256_set1_pd(t.u[1]), u2 = _mm256_set1_pd(t.u[2]);
  const __m256d th = _mm256_set1_pd(t.tan_h), tv = _mm256_set1_pd(t.tan_v), r2 = _mm256_set1_pd(t.range_sq);
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  std::uint64_t bits = 0;
  for (std::uint32_t i = lo & ~3u; i < hi; i += 4) {
    const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + i), e0);
    const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + i), e1);
    const __m256d dz = _mm256_sub_pd(_mm256_loadu_pd(z + i), e2);
    const __m256d depth = dot_avx2(dx, dy, dz, f0, f1, f2);
    const __m256d dist_sq = dot_avx2(dx, dy, dz, dx, dy, dz);
    const __m256d side = _mm256_andnot_pd(sign, dot_avx2(dx, dy, dz, l0, l1, l2));
    const __m256d height = _mm256_andnot_pd(sign, dot_avx2(dx, dy, dz, u0, u1, u2));
    __m256d in = _mm256_and_pd(_mm256_cmp_pd(depth, zero, _CMP_GT_OQ), _mm256_cmp_pd(dist_sq, r2, _CMP_LE_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(side, _mm256_mul_pd(th, depth), _CMP_LE_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(height, _mm256_mul_pd(tv, depth), _CMP_LE_OQ));
    bits |= static_cast<std::uint64_t>(_mm256_movemask_pd(in)) << (i & 63);
  }
  const std::uint32_t n = hi - lo;
  return bits & ((n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1) << (lo & 63));
}

FrustumBits choose_frustum_bits() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") ? frustum_bits_avx2 : frustum_bits_scalar;
}
#else
FrustumBits choose_frustum_bits() { return frustum_bits_scalar; }
#endif

}  // namespace

std::uint64_t FrustumTest::word_bits(const double* x, const double* y, const double* z, std::uint32_t lo,
                                     std::uint32_t hi) const {
  // Chosen once, at the first call. Not by the loader (target_clones, an ifunc): under
  // ThreadSanitizer the chooser would run before TSan's runtime is up, and the program died before main.
  static const FrustumBits chosen = choose_frustum_bits();
  return chosen(*this, x, y, z, lo, hi);
}

VisibilityModel::VisibilityModel(const std::vector<Vec3>& points, const SurfaceUnits& units,
                                 const SparseOccupancy& occlusion, const Camera& camera, double eye_clearance_m)
    : points_(points), units_(units), occlusion_(occlusion), camera_(camera), eye_clearance_m_(eye_clearance_m) {
  for (std::size_t u = 0; u < units_.size(); ++u) reps_.push_back(points_[units_.rep(u)]);
  reps_.pad_groups();

}

bool VisibilityModel::sees_point(const CameraFrame& frame, const Vec3& eye, std::uint32_t i) const {
  return camera_.in_frustum(frame, eye, points_[i]) &&
         line_of_sight_from_target(occlusion_, eye, points_[i], eye_clearance_m_);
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
void VisibilityModel::for_cells_in_frustum(const CameraFrame& f, const Vec3& eye, Visit&& visit) const {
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
        const std::uint32_t first = units_.cell_begin(cl), last = units_.cell_end(cl);
        if (first == last) continue;
        const Vec3 bmin = units_.cell_min(c), bmax = bmin + Vec3::Constant(cs);
        if (box_distance_sq(eye, bmin, bmax) > range * range || !planes.may_touch(eye, bmin, bmax)) continue;
        visit(cl, first, last);
      }
}

template <class Visit>
void VisibilityModel::for_units_in_frustum(const CameraFrame& f, const Vec3& eye, const std::vector<char>* skip,
                                           Visit&& visit) const {
  const FrustumTest test(camera_, f, eye);
  const double *x = reps_.x.data(), *y = reps_.y.data(), *z = reps_.z.data();
  for_cells_in_frustum(f, eye, [&](std::size_t, std::uint32_t first, std::uint32_t last) {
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
    clear[k] = line_of_sight_from_target(occlusion_, eye, points_[units_.rep(units[k])], eye_clearance_m_) ? 1 : 0;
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

void VisibilityModel::in_view_words(const Pose& pose, const LiveUnitBits& live, std::vector<ViewWord>& out) const {
  const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
  const FrustumTest test(camera_, f, pose.position);
  const std::size_t start = out.size();
  // A cell's units are a range of ids: tested word by word, 64 ids at most at a time, and only
  // where some are live. Cells come in ascending order, so a word that two cells share is the
  // last one pushed.
  for_cells_in_frustum(f, pose.position, [&](std::size_t, std::uint32_t first, std::uint32_t last) {
    for (std::uint32_t lo = first; lo < last;) {
      const std::uint32_t w = lo >> 6, hi = std::min(last, (w + 1) * 64);
      const std::uint64_t range = (hi - lo == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << (hi - lo)) - 1) << (lo & 63);
      const std::uint64_t alive = live.live(w) & range;
      if (alive != 0) {
        const std::uint64_t bits = test.word_bits(reps_.x.data(), reps_.y.data(), reps_.z.data(), lo, hi) & alive;
        if (bits != 0) {
          if (out.size() > start && out.back().word == w) out.back().todo |= bits;
          else out.push_back(ViewWord{bits, 0, w});
        }
      }
      lo = hi;
    }
  });
}

std::vector<UnitSet> VisibilityModel::visible_units(const std::vector<Pose>& poses) const {
  std::vector<UnitSet> out(poses.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 4), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = visible_units(poses[i]);
  });
  return out;
}

}  // namespace fcplan
