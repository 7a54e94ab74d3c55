#include "fcplan/capture/photos.hpp"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "fcplan/core/angles.hpp"

namespace fcplan {
namespace {

constexpr double kTimeSlack_s = 1e-9;

// The part [s0, s1] of the ray eye + s dir, s in [0, range], inside the box [lo, hi]; false if none.
bool clip_to_box(const Vec3& eye, const Vec3& dir, double range, const Vec3& lo, const Vec3& hi, double& s0, double& s1) {
  s0 = 0.0;
  s1 = range;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] == 0.0) {
      if (eye[k] < lo[k] || eye[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - eye[k]) / dir[k], b = (hi[k] - eye[k]) / dir[k];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
  }
  return s0 <= s1;
}

// Where the ray eye + s dir (s in [0, range]) first enters an occupied voxel; false if it does not.
// The ray is clipped to the grid first: most rays of a photo that looks past the structure leave
// the grid long before the camera's range.
bool first_hit(const SparseOccupancy& occupied, const Vec3& eye, const Vec3& dir, double range, Vec3& hit) {
  const Vec3 grid_lo = occupied.origin(), grid_hi = grid_lo + occupied.dims().cast<double>() * occupied.resolution();
  double s0 = 0.0, s1 = 0.0;
  if (!clip_to_box(eye, dir, range, grid_lo, grid_hi, s0, s1)) return false;
  bool found = false;
  Index3 at;
  traverse_segment(occupied, eye + s0 * dir, eye + s1 * dir, [&](const Index3& v) {
    if (occupied.get(v) == 0) return true;
    found = true;
    at = v;
    return false;
  });
  if (!found) return false;
  // The entry point: the largest of the near slab distances of the voxel's box.
  const double res = occupied.resolution();
  const Vec3 lo = occupied.origin() + at.cast<double>() * res, hi = lo + Vec3::Constant(res);
  double enter = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (dir[k] == 0.0) continue;
    const double a = (lo[k] - eye[k]) / dir[k], b = (hi[k] - eye[k]) / dir[k];
    enter = std::max(enter, std::min(a, b));
  }
  hit = eye + std::min(enter, range) * dir;
  return true;
}

// The photos of the overlap rule between the viewpoints' photos (see photos.hpp).
class OverlapScheduler {
 public:
  OverlapScheduler(const TimedFlight& flight, const FootprintSampler& sampler, const CaptureConfig& capture)
      : flight_(flight), sampler_(sampler), goal_(capture.front_overlap), gap_(capture.advanced.min_photo_interval_s),
        sample_fp_(flight.samples.size()), have_(flight.samples.size(), 0) {
    fixed_fp_.resize(flight.viewpoints.size());
    tbb::parallel_for(std::size_t{0}, flight.viewpoints.size(),
                      [&](std::size_t f) { fixed_fp_[f] = sampler.footprint(flight.viewpoints[f].pose); });
  }

  // The schedule, each photo with its footprint (in `footprints`).
  std::vector<Photo> run(std::vector<const std::vector<Vec3>*>& footprints) {
    const auto& samples = flight_.samples;
    const auto& fixed = flight_.viewpoints;
    std::vector<Photo> out;
    const std::vector<Vec3> none;
    bool any = false;  // a photo was taken
    Pose last_pose;
    const std::vector<Vec3>* last_fp = &none;
    double last_t = -std::numeric_limits<double>::infinity();
    long ok = -1;              // the latest sample since the last photo that may be taken and still overlaps it
    bool fixed_checked = false;  // whether the overlap with the coming viewpoint photo was checked
    std::size_t f = 0;
    const auto take = [&](const Photo& p, const std::vector<Vec3>& fp) {
      out.push_back(p);
      footprints.push_back(&fp);
      any = true;
      last_pose = p.pose;
      last_fp = &fp;
      last_t = p.t_s;
      ok = -1;
      fixed_checked = false;
    };
    const auto overlap_with_last = [&](const Pose& pose, const std::vector<Vec3>& fp) {
      if (!any) return fp.empty() ? 1.0 : 0.0;
      return sampler_.overlap(last_pose, *last_fp, pose, fp);
    };
    const auto take_sample = [&](std::size_t j) {
      take({samples[j].t_s, samples[j].pose, -1}, footprint(j));
    };
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const double t = samples[j].t_s;
      while (f < fixed.size() && fixed[f].t_s <= t + kTimeSlack_s) {
        take(fixed[f], fixed_fp_[f]);
        ++f;
      }
      if (t < last_t + gap_ - kTimeSlack_s) continue;
      // Within the gap before the next viewpoint's photo: no photo here; but if that photo will not
      // overlap the last one enough, the latest photo allowed before the gap is taken.
      if (f < fixed.size() && t > fixed[f].t_s - gap_ + kTimeSlack_s) {
        if (!fixed_checked) {
          fixed_checked = true;
          if (ok >= 0 && overlap_with_last(fixed[f].pose, fixed_fp_[f]) < goal_) take_sample(static_cast<std::size_t>(ok));
        }
        continue;
      }
      if (overlap_with_last(samples[j].pose, footprint(j)) >= goal_) {
        ok = static_cast<long>(j);
        continue;
      }
      // The overlap fell below the goal here: the photo goes at the last instant that still met
      // it, or here when none could (the rate cap).
      if (ok >= 0) {
        take_sample(static_cast<std::size_t>(ok));
        if (t >= last_t + gap_ - kTimeSlack_s && overlap_with_last(samples[j].pose, footprint(j)) >= goal_)
          ok = static_cast<long>(j);
      } else {
        take_sample(j);
      }
    }
    for (; f < fixed.size(); ++f) take(fixed[f], fixed_fp_[f]);
    return out;
  }

 private:
  // Sample j's footprint. Only the samples the scan reaches need one (those within the gap after a
  // photo are skipped): they are cast on demand, a few ahead at once on all cores.
  const std::vector<Vec3>& footprint(std::size_t j) {
    if (!have_[j]) {
      constexpr std::size_t kAhead = 2;
      const std::size_t end = std::min(j + kAhead, sample_fp_.size());
      tbb::parallel_for(j, end, [&](std::size_t k) {
        if (!have_[k]) sample_fp_[k] = sampler_.footprint(flight_.samples[k].pose);
      });
      std::fill(have_.begin() + static_cast<std::ptrdiff_t>(j), have_.begin() + static_cast<std::ptrdiff_t>(end), 1);
    }
    return sample_fp_[j];
  }

  const TimedFlight& flight_;
  const FootprintSampler& sampler_;
  double goal_, gap_;
  std::vector<std::vector<Vec3>> sample_fp_, fixed_fp_;
  std::vector<char> have_;
};

// A photo every `interval` s of flight (sample instants), besides the viewpoints' photos, none
// within `gap` of another.
std::vector<Photo> interval_schedule(const TimedFlight& flight, double interval, double gap) {
  std::vector<Photo> out;
  const auto& samples = flight.samples;
  const auto& fixed = flight.viewpoints;
  if (samples.empty()) return fixed;
  const double t0 = samples.front().t_s;
  double next = t0, last_t = -std::numeric_limits<double>::infinity();
  std::size_t f = 0;
  for (const TimedPose& s : samples) {
    while (f < fixed.size() && fixed[f].t_s <= s.t_s + kTimeSlack_s) {
      out.push_back(fixed[f]);
      last_t = fixed[f++].t_s;
    }
    if (s.t_s < next - kTimeSlack_s) continue;
    next = t0 + (std::floor((s.t_s - t0 + kTimeSlack_s) / interval) + 1.0) * interval;
    const bool near_fixed = f < fixed.size() && fixed[f].t_s < s.t_s + gap - kTimeSlack_s;
    if (s.t_s < last_t + gap - kTimeSlack_s || near_fixed) continue;
    out.push_back({s.t_s, s.pose, -1});
    last_t = s.t_s;
  }
  for (; f < fixed.size(); ++f) out.push_back(fixed[f]);
  return out;
}

// The flight's pose at time t, between its samples (linear; yaw the shorter way): the samples are
// 0.1 s apart, a few millimetres of flight either side.
Pose pose_at(const std::vector<TimedPose>& samples, double t) {
  const auto after = std::lower_bound(samples.begin(), samples.end(), t,
                                      [](const TimedPose& s, double at) { return s.t_s < at; });
  if (after == samples.begin()) return samples.front().pose;
  if (after == samples.end()) return samples.back().pose;
  const TimedPose& a = *(after - 1);
  const TimedPose& b = *after;
  const double u = (t - a.t_s) / std::max(b.t_s - a.t_s, 1e-12);
  Pose p;
  p.position = a.pose.position + u * (b.pose.position - a.pose.position);
  p.pitch_rad = a.pose.pitch_rad + u * (b.pose.pitch_rad - a.pose.pitch_rad);
  p.yaw_rad = a.pose.yaw_rad + u * angle_diff(b.pose.yaw_rad, a.pose.yaw_rad);
  return p;
}

// Photos the schedule must take at their instants: each viewpoint's, the first and the last, and
// those added for multi-view coverage (chosen for the points they see).
bool fixed_instant(const std::vector<Photo>& photos, std::size_t k) {
  return k == 0 || k + 1 == photos.size() || photos[k].viewpoint >= 0 || photos[k].for_views;
}

// The overlap statistics of consecutive photos (PhotoSchedule::min_overlap, short_overlaps).
void overlap_figures(PhotoSchedule& s, const FootprintSampler& sampler, double goal) {
  std::vector<std::vector<Vec3>> fp(s.photos.size());
  tbb::parallel_for(std::size_t{0}, s.photos.size(), [&](std::size_t k) { fp[k] = sampler.footprint(s.photos[k].pose); });
  s.min_overlap = 1.0;
  s.short_overlaps = 0;
  for (std::size_t k = 1; k < s.photos.size(); ++k) {
    const double o = sampler.overlap(s.photos[k - 1].pose, fp[k - 1], s.photos[k].pose, fp[k]);
    s.min_overlap = std::min(s.min_overlap, o);
    s.short_overlaps += o < goal;
  }
}

}  // namespace

FootprintSampler::FootprintSampler(const SparseOccupancy& occupied, const Camera& camera, int rays_across)
    : occupied_(occupied), camera_(camera), nx_(std::max(2, rays_across)) {
  ny_ = std::max(2, static_cast<int>(std::lround(nx_ * camera.tan_half_vfov() / camera.tan_half_hfov())));
}

std::vector<Vec3> FootprintSampler::footprint(const Pose& pose) const {
  std::vector<Vec3> out;
  const CameraFrame f = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
  const double th = camera_.tan_half_hfov(), tv = camera_.tan_half_vfov();
  for (int j = 0; j < ny_; ++j) {
    const double v = (-1.0 + (2.0 * j + 1.0) / ny_) * tv;
    for (int i = 0; i < nx_; ++i) {
      const double u = (-1.0 + (2.0 * i + 1.0) / nx_) * th;
      const Vec3 dir = (f.forward + u * f.left + v * f.up).normalized();
      Vec3 hit;
      if (first_hit(occupied_, pose.position, dir, camera_.max_range(), hit)) out.push_back(hit);
    }
  }
  return out;
}

double FootprintSampler::overlap(const Pose& a, const std::vector<Vec3>& fa, const Pose& b,
                                 const std::vector<Vec3>& fb) const {
  if (fa.empty() && fb.empty()) return 1.0;
  if (fa.empty() || fb.empty()) return 0.0;
  const auto share = [&](const Pose& viewer, const std::vector<Vec3>& fp) {
    const CameraFrame f = CameraFrame::of(viewer.pitch_rad, viewer.yaw_rad);
    std::size_t in = 0;
    for (const Vec3& p : fp) in += camera_.in_frustum(f, viewer.position, p) ? 1 : 0;
    return static_cast<double>(in) / static_cast<double>(fp.size());
  };
  // A sampled share is within half a ray spacing of the footprint's area share (along either axis).
  const double slack = 0.5 / std::min(nx_, ny_);
  return std::max(0.0, std::min(share(b, fa), share(a, fb)) - slack);
}

TimedFlight timed_flight(const TrajectoryResult& trajectory, const CoveragePath& path) {
  TimedFlight out;
  for (const TrajectoryState& s : trajectory.samples) out.samples.push_back({s.t_s, {s.position, s.pitch_rad, s.yaw_rad}});
  std::vector<char> done;
  for (std::size_t w = 0; w < path.waypoints.size() && w < trajectory.waypoint_times_s.size(); ++w) {
    const int v = path.waypoints[w].viewpoint;
    if (v < 0) continue;
    if (static_cast<std::size_t>(v) >= done.size()) done.resize(static_cast<std::size_t>(v) + 1, 0);
    if (done[static_cast<std::size_t>(v)]) continue;
    done[static_cast<std::size_t>(v)] = 1;
    const TrajectoryState s = trajectory.trajectory.sample(trajectory.waypoint_times_s[w]);
    out.viewpoints.push_back({s.t_s, {s.position, s.pitch_rad, s.yaw_rad}, v});
  }
  std::stable_sort(out.viewpoints.begin(), out.viewpoints.end(), [](const Photo& a, const Photo& b) { return a.t_s < b.t_s; });
  return out;
}

PhotoSchedule schedule_photos(const TimedFlight& flight, const SparseOccupancy& occupied, const CaptureStageConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  config.validate();
  const Camera camera(config.camera);
  const FootprintSampler sampler(occupied, camera, config.capture.advanced.footprint_rays);
  const double gap = config.capture.advanced.min_photo_interval_s;
  PhotoSchedule out;
  if (config.capture.interval_s) {
    out.photos = interval_schedule(flight, *config.capture.interval_s, gap);
  } else {
    OverlapScheduler scheduler(flight, sampler, config.capture);
    std::vector<const std::vector<Vec3>*> footprints;
    out.photos = scheduler.run(footprints);
    for (std::size_t k = 1; k < out.photos.size(); ++k) {
      const double o = sampler.overlap(out.photos[k - 1].pose, *footprints[k - 1], out.photos[k].pose, *footprints[k]);
      out.min_overlap = std::min(out.min_overlap, o);
      out.short_overlaps += o < config.capture.front_overlap;
    }
  }
  for (const Photo& p : out.photos) (p.viewpoint >= 0 ? out.at_viewpoints : out.between) += 1;
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void space_photos_evenly(PhotoSchedule& schedule, const TimedFlight& flight, const SparseOccupancy& occupied,
                         const CaptureStageConfig& config, const StretchCheck& keep) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Photo>& photos = schedule.photos;
  if (photos.size() < 3 || flight.samples.empty()) return;
  for (std::size_t a = 0; a + 1 < photos.size();) {
    std::size_t b = a + 1;
    while (!fixed_instant(photos, b)) ++b;
    const double t0 = photos[a].t_s, step = (photos[b].t_s - t0) / static_cast<double>(b - a);
    const std::vector<Photo> before(photos.begin() + static_cast<std::ptrdiff_t>(a + 1),
                                    photos.begin() + static_cast<std::ptrdiff_t>(b));
    std::vector<Photo> after;
    for (std::size_t k = a + 1; k < b; ++k) {
      const double t = t0 + static_cast<double>(k - a) * step;
      after.push_back({t, pose_at(flight.samples, t), -1});
    }
    if (!after.empty() && (!keep || keep(before, after)))
      std::copy(after.begin(), after.end(), photos.begin() + static_cast<std::ptrdiff_t>(a + 1));
    a = b;
  }
  if (!config.capture.interval_s) {
    const Camera camera(config.camera);
    overlap_figures(schedule, FootprintSampler(occupied, camera, config.capture.advanced.footprint_rays),
                    config.capture.front_overlap);
  }
  schedule.time_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace fcplan
