#include "fcplan/capture/multiview.hpp"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <unordered_map>

#include "fcplan/eval/coverage_model.hpp"

namespace fcplan {
namespace {

constexpr double kTimeSlack_s = 1e-9;
constexpr std::size_t kPhotoBlock = 4;  // photos tested at once (in parallel), against what those before left

std::vector<TargetViews> views_of(const eval::CoverageModel& model, const std::vector<Pose>& photos,
                                  const MultiViewRule& rule) {
  const std::vector<Vec3>& points = model.points();
  std::vector<TargetViews> views(points.size());
  // Targets covered by the blocks before are not tested again: their deficit cannot rise.
  std::vector<char> covered(points.size(), 0);
  std::vector<std::vector<std::uint32_t>> seen;
  for (std::size_t first = 0; first < photos.size(); first += kPhotoBlock) {
    const std::size_t count = std::min(kPhotoBlock, photos.size() - first);
    seen.assign(count, {});
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) { seen[k] = model.visible_from(photos[first + k], &covered); });
    // Merged in photo order: the kept directions do not depend on the thread count.
    for (std::size_t k = 0; k < count; ++k)
      for (std::uint32_t i : seen[k]) {
        views[i].add(view_direction(points[i], photos[first + k].position), rule);
        covered[i] = views[i].deficit(rule) == 0;
      }
  }
  return views;
}

// One target per occupied voxel of the occlusion grid (its first point), weighted by the voxel's
// points: the shares of points stay the cloud's, at a cost set by the surface's area, not by how
// densely it was scanned.
struct Targets {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> weight;
};
Targets targets_of(const std::vector<Vec3>& cloud, double voxel_m) {
  Targets out;
  std::unordered_map<std::uint64_t, std::uint32_t> slot;
  slot.reserve(cloud.size());
  for (const Vec3& p : cloud) {
    const Eigen::Vector3d q = (p / voxel_m).array().floor();
    // 21 bits a coordinate (voxels up to +-1 M from the origin, 200 km at 0.2 m), packed.
    const auto bits = [](double v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + (1 << 20)) & 0x1FFFFF; };
    const std::uint64_t key = bits(q.x()) << 42 | bits(q.y()) << 21 | bits(q.z());
    const auto [it, fresh] = slot.try_emplace(key, static_cast<std::uint32_t>(out.points.size()));
    if (fresh) {
      out.points.push_back(p);
      out.weight.push_back(0);
    }
    ++out.weight[it->second];
  }
  return out;
}

}  // namespace

MultiViewPhotos add_photos_for_views(PhotoSchedule& schedule, const TimedFlight& flight, const std::vector<Vec3>& cloud,
                                     const CaptureStageConfig& config, double voxel_m) {
  const auto start = std::chrono::steady_clock::now();
  config.validate();
  MultiViewPhotos out;
  const MultiViewRule rule{config.capture.min_views, config.capture.min_triangulation_deg};
  if (rule.k < 2 || cloud.empty()) return out;
  const Targets targets = targets_of(cloud, voxel_m);
  const std::vector<Vec3>& points = targets.points;
  out.targets = points.size();
  // The targets' occupancy is the cloud's: each occupied voxel holds a target.
  const eval::CoverageModel model(points, config.camera, voxel_m);
  std::vector<Pose> poses;
  for (const Photo& p : schedule.photos) poses.push_back(p.pose);
  const std::vector<TargetViews> views = views_of(model, poses, rule);

  KCoverProblem problem;
  problem.rule = rule;
  std::vector<std::uint32_t> short_ids;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (views[i].deficit(rule) > 0) {
      short_ids.push_back(i);
      problem.targets.push_back(points[i]);
      problem.prior.push_back(views[i]);
      problem.weight.push_back(targets.weight[i]);
    }
  out.short_before = out.short_after = short_ids.size();
  if (!short_ids.empty()) {
    // The instants a photo may still go: at least the gap from every photo of the schedule.
    const double gap = config.capture.advanced.min_photo_interval_s;
    std::vector<double> taken;
    for (const Photo& p : schedule.photos) taken.push_back(p.t_s);
    std::sort(taken.begin(), taken.end());
    std::vector<std::size_t> instants;
    for (std::size_t j = 0; j < flight.samples.size(); ++j) {
      const double t = flight.samples[j].t_s;
      const auto next = std::lower_bound(taken.begin(), taken.end(), t);
      const bool clear_after = next == taken.end() || *next >= t + gap - kTimeSlack_s;
      const bool clear_before = next == taken.begin() || *(next - 1) <= t - gap + kTimeSlack_s;
      if (clear_after && clear_before) instants.push_back(j);
    }
    std::vector<KCoverCandidate> all(instants.size());
    tbb::parallel_for(std::size_t{0}, instants.size(), [&](std::size_t k) {
      const Pose& pose = flight.samples[instants[k]].pose;
      all[k].eye = pose.position;
      const CameraFrame frame = CameraFrame::of(pose.pitch_rad, pose.yaw_rad);
      for (std::uint32_t t = 0; t < short_ids.size(); ++t)
        if (model.sees_point(frame, pose.position, short_ids[t])) all[k].sees.push_back(t);
    });
    std::vector<KCoverCandidate> candidates;
    std::vector<double> when;
    std::vector<std::size_t> sample;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (!all[k].sees.empty()) {
        candidates.push_back(std::move(all[k]));
        when.push_back(flight.samples[instants[k]].t_s);
        sample.push_back(instants[k]);
      }
    // A pick rules out the instants within the gap of it (the candidates are in time order).
    const auto excludes = [&](int i, std::vector<char>& out_of_play) {
      for (int j = i - 1; j >= 0 && when[j] > when[i] - gap + kTimeSlack_s; --j) out_of_play[j] = 1;
      for (int j = i + 1; j < static_cast<int>(when.size()) && when[j] < when[i] + gap - kTimeSlack_s; ++j)
        out_of_play[j] = 1;
    };
    const std::vector<int> picks = greedy_k_cover(problem, candidates, excludes);
    for (int i : picks) schedule.photos.push_back({when[i], flight.samples[sample[i]].pose, -1, true});
    std::stable_sort(schedule.photos.begin(), schedule.photos.end(),
                     [](const Photo& a, const Photo& b) { return a.t_s < b.t_s; });
    out.added = static_cast<int>(picks.size());
    schedule.between += out.added;
    schedule.for_views += out.added;
    const std::vector<TargetViews> after = views_after(problem, candidates, picks);
    out.short_after = static_cast<std::size_t>(
        std::count_if(after.begin(), after.end(), [&](const TargetViews& v) { return v.deficit(rule) > 0; }));
  }
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  schedule.time_ms += out.time_ms;
  return out;
}

struct ViewsKept::State {
  Targets targets;
  eval::CoverageModel model;
  int k = 1;
  std::vector<int> count;  // per target: photos that see it
  State(Targets t, const CaptureStageConfig& config, double voxel_m)
      : targets(std::move(t)), model(targets.points, config.camera, voxel_m), k(config.capture.min_views),
        count(targets.points.size(), 0) {}
  std::vector<std::vector<std::uint32_t>> seen_by(const std::vector<Photo>& photos) const {
    std::vector<std::vector<std::uint32_t>> out(photos.size());
    tbb::parallel_for(std::size_t{0}, photos.size(), [&](std::size_t j) { out[j] = model.visible_from(photos[j].pose); });
    return out;
  }
};

ViewsKept::ViewsKept(const PhotoSchedule& schedule, const std::vector<Vec3>& cloud, const CaptureStageConfig& config,
                     double voxel_m)
    : state_(std::make_shared<State>(targets_of(cloud, voxel_m), config, voxel_m)) {
  for (const auto& seen : state_->seen_by(schedule.photos))
    for (std::uint32_t i : seen) ++state_->count[i];
}

bool ViewsKept::operator()(const std::vector<Photo>& before, const std::vector<Photo>& after) {
  State& s = *state_;
  std::unordered_map<std::uint32_t, int> change;  // per target touched: photos seeing it after - before
  for (const auto& seen : s.seen_by(before))
    for (std::uint32_t i : seen) --change[i];
  for (const auto& seen : s.seen_by(after))
    for (std::uint32_t i : seen) ++change[i];
  long long gained = 0;  // weighted targets that reach k, less those that fall below it
  for (const auto& [i, d] : change) {
    const bool was = s.count[i] >= s.k, is = s.count[i] + d >= s.k;
    gained += (static_cast<long long>(is) - static_cast<long long>(was)) * s.targets.weight[i];
  }
  if (gained < 0) return false;
  for (const auto& [i, d] : change) s.count[i] += d;
  return true;
}

}  // namespace fcplan
