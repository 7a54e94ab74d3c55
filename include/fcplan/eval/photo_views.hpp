// What a set of photos gives each point of the evaluation cloud, for photogrammetry: how many photos
// see it (the coverage metric's "seen": frustum, range, occlusion), how far apart their viewing
// directions are (the triangulation angle), how finely the best of them samples it (GSD) and how
// squarely (incidence). The capture figures of report.json and `fcplan eval --photos` summarise it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/eval/coverage_model.hpp"

namespace fcplan::eval {

// Per point of the cloud.
struct PhotoViews {
  std::vector<std::uint16_t> count;     // photos that see it
  // The largest angle between the directions from which two of its photos see it (0 when seen once
  // or never). Exact up to kKeptDirections photos; past that, each later photo is compared with the
  // first kKeptDirections only (a lower bound).
  std::vector<float> spread_deg;
  std::vector<float> best_depth_m;      // the smallest depth (along the optical axis) among its photos; +inf unseen
  std::vector<float> best_incidence_deg;  // the smallest angle between a viewing ray and its surface normal; NaN unseen
  static constexpr int kKeptDirections = 8;

  std::size_t size() const { return count.size(); }
  // Seen by at least k photos, two of which differ in direction by at least min_angle_deg when k >= 2
  // (capture.min_views and capture.min_triangulation_deg; 0 turns the angle rule off).
  bool covered(std::size_t i, int k, double min_angle_deg) const {
    if (count[i] < k) return false;
    return k < 2 || min_angle_deg <= 0.0 || spread_deg[i] >= min_angle_deg;
  }
};

// The views of every point of `model`'s cloud from `photos` (poses with a non-finite field see
// nothing). `normals`: one unit normal per point (unoriented), or empty for no incidence figures.
// Parallel (oneTBB) over photos, then over points; the result does not depend on the thread count.
PhotoViews photo_views(const CoverageModel& model, const std::vector<Pose>& photos, const std::vector<Vec3>& normals);

// report.json `capture` and `fcplan eval --photos`: the photo schedule's figures on the evaluation cloud.
struct CaptureMetrics {
  std::size_t photos = 0;
  double duration_s = 0.0;              // first to last photo
  double max_photos_per_s = 0.0;        // the most photos in any window of 1 s
  double seen_1 = 0.0, seen_2 = 0.0, seen_3 = 0.0;  // percent of points seen from >= 1, 2, 3 photos
  int min_views = 1;
  double min_triangulation_deg = 0.0;
  double covered = 0.0;                 // percent seen by min_views photos (with the angle rule)
  std::optional<double> median_spread_deg;     // over the points seen at least twice
  std::optional<double> median_incidence_deg;  // of each seen point's best (smallest) incidence
  std::optional<double> incidence_over_60;     // percent of seen points whose best incidence exceeds 60 deg
  // GSD (mm/px) each seen point gets in its best photo: empty for a camera without a datasheet.
  struct Gsd {
    double median = 0.0, p95 = 0.0, max = 0.0;
    std::optional<double> target;       // capture.gsd_mm_per_px
    std::optional<double> worse_than_target;  // percent of seen points
  };
  std::optional<Gsd> gsd;
  std::size_t points = 0;            // of the evaluation cloud
  std::size_t points_evaluated = 0;  // the figures' sample of them (every point up to kMaxCapturePoints)
  double time_ms = 0.0;
};

// Past this many points the capture figures are those of an even sample of the cloud (every k-th
// point): their per-point views (eight directions each) would take ~100 bytes a point, half a
// gigabyte and half a minute on the 5-million-point MBS, for shares that a million points already
// give to a tenth of a percent.
inline constexpr std::size_t kMaxCapturePoints = 1000000;

// Throws InputError for an empty cloud or photo times that decrease. With `views` asked for, every
// point is evaluated.
CaptureMetrics capture_metrics(const std::vector<Vec3>& cloud, const std::vector<TimedPose>& photos,
                               const EvalStageConfig& config, PhotoViews* views = nullptr);

// The figures of given views (for a caller that has them already).
CaptureMetrics summarise(const PhotoViews& views, const std::vector<TimedPose>& photos, const EvalStageConfig& config);

}  // namespace fcplan::eval
