#include "fcplan/eval/photo_views.hpp"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/normals.hpp"

namespace fcplan::eval {
namespace {

constexpr int kKept = PhotoViews::kKeptDirections;
// Photos whose visible sets are held at once (memory: a block's sets), and the points merged per
// task: fixed sizes, so that the merge order never depends on the thread count.
constexpr std::size_t kPhotoBlock = 128;
constexpr std::size_t kPointsPerTask = 4096;
constexpr int kNormalNeighbours = 10;

// Per point while merging: the directions kept and the smallest cosine between two of them.
struct Merge {
  std::vector<float> dirs;       // kKept x 3 per point
  std::vector<std::uint8_t> kept;
  std::vector<float> min_cos;    // 1 = no pair yet
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The value below which a share q of `v` lies (nearest rank).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(std::min(k, v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

bool finite(const TimedPose& p) {
  return std::isfinite(p.t_s) && p.pose.position.allFinite() && std::isfinite(p.pose.pitch_rad) &&
         std::isfinite(p.pose.yaw_rad);
}

}  // namespace

PhotoViews photo_views(const CoverageModel& model, const std::vector<Pose>& photos, const std::vector<Vec3>& normals) {
  const std::vector<Vec3>& cloud = model.points();
  const std::size_t n = cloud.size();
  const bool with_normals = normals.size() == n;
  PhotoViews out;
  out.count.assign(n, 0);
  out.spread_deg.assign(n, 0.0f);
  out.best_depth_m.assign(n, std::numeric_limits<float>::infinity());
  out.best_incidence_deg.assign(n, std::numeric_limits<float>::quiet_NaN());
  Merge m;
  m.dirs.assign(n * kKept * 3, 0.0f);
  m.kept.assign(n, 0);
  m.min_cos.assign(n, 1.0f);
  std::vector<float> best_cos_incidence(n, -1.0f);

  std::vector<std::vector<std::uint32_t>> seen;
  for (std::size_t first = 0; first < photos.size(); first += kPhotoBlock) {
    const std::size_t count = std::min(kPhotoBlock, photos.size() - first);
    seen.assign(count, {});
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) { seen[k] = model.visible_from(photos[first + k]); });
    const std::size_t tasks = (n + kPointsPerTask - 1) / kPointsPerTask;
    tbb::parallel_for(std::size_t{0}, tasks, [&](std::size_t task) {
      const auto lo = static_cast<std::uint32_t>(task * kPointsPerTask);
      const auto hi = static_cast<std::uint32_t>(std::min(n, (task + 1) * kPointsPerTask));
      for (std::size_t k = 0; k < count; ++k) {
        const Pose& pose = photos[first + k];
        const Vec3 forward = CameraFrame::of(pose.pitch_rad, pose.yaw_rad).forward;
        const auto& list = seen[k];
        for (auto it = std::lower_bound(list.begin(), list.end(), lo); it != list.end() && *it < hi; ++it) {
          const std::uint32_t i = *it;
          const Vec3 d = cloud[i] - pose.position;
          const double len = d.norm();
          if (!(len > 0.0)) continue;
          const Vec3 ray = d / len;  // camera to point
          if (out.count[i] < std::numeric_limits<std::uint16_t>::max()) ++out.count[i];
          out.best_depth_m[i] = std::min(out.best_depth_m[i], static_cast<float>(d.dot(forward)));
          if (with_normals) {
            const float c = static_cast<float>(std::abs(ray.dot(normals[i])));
            best_cos_incidence[i] = std::max(best_cos_incidence[i], c);
          }
          float* dirs = m.dirs.data() + static_cast<std::size_t>(i) * kKept * 3;
          for (int j = 0; j < m.kept[i]; ++j) {
            const float c = static_cast<float>(ray.x()) * dirs[3 * j] + static_cast<float>(ray.y()) * dirs[3 * j + 1] +
                            static_cast<float>(ray.z()) * dirs[3 * j + 2];
            m.min_cos[i] = std::min(m.min_cos[i], c);
          }
          if (m.kept[i] < kKept) {
            float* slot = dirs + 3 * m.kept[i];
            slot[0] = static_cast<float>(ray.x()), slot[1] = static_cast<float>(ray.y()), slot[2] = static_cast<float>(ray.z());
            ++m.kept[i];
          }
        }
      }
    });
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.spread_deg[i] = static_cast<float>(rad2deg(std::acos(std::clamp(static_cast<double>(m.min_cos[i]), -1.0, 1.0))));
    if (best_cos_incidence[i] >= 0.0f)
      out.best_incidence_deg[i] =
          static_cast<float>(rad2deg(std::acos(std::clamp(static_cast<double>(best_cos_incidence[i]), 0.0, 1.0))));
  }
  return out;
}

CaptureMetrics summarise(const PhotoViews& views, const std::vector<TimedPose>& photos, const EvalStageConfig& config) {
  CaptureMetrics c;
  c.photos = photos.size();
  if (!photos.empty()) c.duration_s = photos.back().t_s - photos.front().t_s;
  // The most photos with times in any [t, t + 1 s): windows starting at a photo suffice.
  for (std::size_t a = 0, b = 0; a < photos.size(); ++a) {
    b = std::max(b, a);
    while (b < photos.size() && photos[b].t_s < photos[a].t_s + 1.0 - 1e-9) ++b;
    c.max_photos_per_s = std::max(c.max_photos_per_s, static_cast<double>(b - a));
  }
  c.min_views = config.capture.min_views;
  c.min_triangulation_deg = config.capture.min_triangulation_deg;
  const std::size_t n = views.size();
  if (n == 0) return c;
  std::size_t s1 = 0, s2 = 0, s3 = 0, covered = 0, over60 = 0;
  std::vector<double> spreads, incidences, gsd;
  for (std::size_t i = 0; i < n; ++i) {
    const int k = views.count[i];
    s1 += k >= 1, s2 += k >= 2, s3 += k >= 3;
    covered += views.covered(i, c.min_views, c.min_triangulation_deg);
    if (k >= 2) spreads.push_back(views.spread_deg[i]);
    if (k >= 1 && std::isfinite(views.best_incidence_deg[i])) {
      incidences.push_back(views.best_incidence_deg[i]);
      over60 += views.best_incidence_deg[i] > 60.0f;
    }
    if (k >= 1) {
      if (const auto g = config.camera.gsd_mm_per_px(views.best_depth_m[i])) gsd.push_back(*g);
    }
  }
  const auto pct = [&](std::size_t v) { return 100.0 * static_cast<double>(v) / static_cast<double>(n); };
  c.seen_1 = pct(s1), c.seen_2 = pct(s2), c.seen_3 = pct(s3), c.covered = pct(covered);
  if (!spreads.empty()) c.median_spread_deg = median_of(spreads);
  if (!incidences.empty()) {
    c.median_incidence_deg = median_of(incidences);
    c.incidence_over_60 = 100.0 * static_cast<double>(over60) / static_cast<double>(incidences.size());
  }
  if (!gsd.empty()) {
    CaptureMetrics::Gsd g;
    g.median = median_of(gsd);
    g.p95 = quantile(gsd, 0.95);
    g.max = *std::max_element(gsd.begin(), gsd.end());
    g.target = config.capture.gsd_mm_per_px;
    if (g.target) {
      const auto worse = std::count_if(gsd.begin(), gsd.end(), [&](double v) { return v > *g.target; });
      g.worse_than_target = 100.0 * static_cast<double>(worse) / static_cast<double>(gsd.size());
    }
    c.gsd = g;
  }
  return c;
}

CaptureMetrics capture_metrics(const std::vector<Vec3>& cloud, const std::vector<TimedPose>& photos,
                               const EvalStageConfig& config, PhotoViews* views_out) {
  const auto start = std::chrono::steady_clock::now();
  config.validate();
  if (cloud.empty()) throw InputError("evaluation cloud is empty: give the scene's surface cloud");
  std::vector<TimedPose> kept;
  for (std::size_t i = 0; i < photos.size(); ++i) {
    if (!finite(photos[i])) continue;
    if (!kept.empty() && photos[i].t_s < kept.back().t_s)
      throw InputError("photo " + std::to_string(i) + " has time " + std::to_string(photos[i].t_s) +
                       " s, before the previous photo's; sort the photos by time");
    kept.push_back(photos[i]);
  }
  const std::size_t stride = views_out ? 1 : (cloud.size() + kMaxCapturePoints - 1) / kMaxCapturePoints;
  std::vector<Vec3> sample;
  if (stride > 1)
    for (std::size_t i = 0; i < cloud.size(); i += stride) sample.push_back(cloud[i]);
  const std::vector<Vec3>& points = stride > 1 ? sample : cloud;
  const CoverageModel model(points, config.camera, *config.eval.voxel_m);
  const KdTree tree(points);
  const std::vector<Vec3> normals = pca_normals(tree, kNormalNeighbours);
  std::vector<Pose> poses;
  poses.reserve(kept.size());
  for (const TimedPose& p : kept) poses.push_back(p.pose);
  PhotoViews views = photo_views(model, poses, normals);
  CaptureMetrics c = summarise(views, kept, config);
  c.points = cloud.size();
  c.points_evaluated = points.size();
  if (views_out) *views_out = std::move(views);
  c.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return c;
}

}  // namespace fcplan::eval
