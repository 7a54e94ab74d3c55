#include "fcplan/viewpoints/multiview_repair.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "fcplan/core/angles.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/viewpoints/uncovered.hpp"

namespace fcplan {
namespace {

constexpr std::size_t kPhotoBlock = 4;  // photos tested at once, against what those before left
constexpr double kTiltDeg = 25.0;       // off the photos' mean direction: apart from most of them
// A viewpoint is added only when it brings this share of the cloud to the rule: each costs a detour.
// Christ (71,643 points), min_gain 50 / 150 / 400 points: +11 / +4 / +1 viewpoints, covered (K = 3,
// 10 deg) 98.86 / 98.88 / 98.61 %, flight 290.9 / 276.0 / 275.9 s (min_views 1: 65, 97.57 %, 278.6 s).
constexpr double kMinGainShare = 0.002;

}  // namespace

MultiViewRepair repair_multiview(const SurfaceCloud& cloud, const ViewpointResult& viewpoints,
                                 const std::vector<Pose>& photos, const ViewpointStageConfig& config,
                                 const MultiViewRule& rule) {
  const auto start = std::chrono::steady_clock::now();
  config.validate();
  MultiViewRepair out;
  if (rule.k < 2 || cloud.points.empty()) return out;
  const std::vector<Vec3>& points = cloud.points;
  const SurfaceUnits units(points, viewpoints.map.occupied);
  const SparseOccupancy occlusion = SparseOccupancy::of_points(points, *config.eval.voxel_m);
  const Camera camera(config.camera);
  // Photos fly closer to the surface than viewpoints may: no eye clearance is assumed.
  const VisibilityModel visibility(points, units, occlusion, camera, 0.0);
  const SafetyModel safety(viewpoints.map, units, points, config);

  // The photos' views of each unit, in photo order.
  std::vector<TargetViews> views(units.size());
  std::vector<char> covered(units.size(), 0);
  for (std::size_t first = 0; first < photos.size(); first += kPhotoBlock) {
    const std::size_t count = std::min(kPhotoBlock, photos.size() - first);
    std::vector<UnitSet> seen(count);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) { seen[k] = visibility.visible_units(photos[first + k], &covered); });
    for (std::size_t k = 0; k < count; ++k)
      for (std::uint32_t u : seen[k]) {
        views[u].add(view_direction(visibility.rep_point(u), photos[first + k].position), rule);
        covered[u] = views[u].deficit(rule) == 0;
      }
  }
  KCoverProblem problem;
  problem.rule = rule;
  std::vector<std::uint32_t> short_units;
  std::vector<int> target_of(units.size(), -1);
  for (std::uint32_t u = 0; u < units.size(); ++u)
    if (!covered[u]) {
      target_of[u] = static_cast<int>(short_units.size());
      short_units.push_back(u);
      problem.targets.push_back(visibility.rep_point(u));
      problem.weight.push_back(units.weight(u));
      problem.prior.push_back(views[u]);
      out.short_points += units.weight(u);
    }
  const auto min_gain = std::max(static_cast<std::uint64_t>(std::max(1, config.viewpoints.advanced.min_gain_points)),
                                 static_cast<std::uint64_t>(kMinGainShare * static_cast<double>(points.size())));
  if (out.short_points < min_gain) return out;

  // Per short unit a base direction: the mean of its photos' directions, else its normal turned
  // away from the cloud's centre.
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  std::vector<Vec3> base(units.size(), Vec3::Zero());
  std::vector<char> include(units.size(), 0);
  for (std::uint32_t u : short_units) {
    include[u] = 1;
    Vec3 b = Vec3::Zero();
    for (const Vec3& d : views[u].directions) b += d;
    if (b.norm() < 1e-6) {
      b = units.normal(u);
      if (b.dot(visibility.rep_point(u) - centre) < 0.0) b = -b;
    }
    base[u] = b.normalized();
    if (!base[u].allFinite()) base[u] = Vec3::UnitZ();
  }
  const std::vector<std::uint32_t> seeds = seed_units(units, points, base, include, 2);
  const double distance = *config.viewpoints.distance_m;
  const double tilt = deg2rad(kTiltDeg);
  std::vector<std::vector<Pose>> found(seeds.size());
  tbb::parallel_for(std::size_t{0}, seeds.size(), [&](std::size_t k) {
    const std::uint32_t u = seeds[k];
    const Vec3& b = base[u];
    Vec3 e1, e2;
    perpendiculars(b, e1, e2);
    const Vec3 dirs[] = {b, std::cos(tilt) * b + std::sin(tilt) * e1, std::cos(tilt) * b - std::sin(tilt) * e1,
                         std::cos(tilt) * b + std::sin(tilt) * e2, std::cos(tilt) * b - std::sin(tilt) * e2};
    for (double share : {1.0, 0.7})
      for (const Vec3& d : dirs) {
        const Pose pose = pose_looking_back(visibility.rep_point(u), d, share * distance, camera);
        if (safety.safe(pose.position) && visibility.sees_unit(pose, u)) found[k].push_back(pose);
      }
  });
  std::vector<Pose> poses;
  for (const auto& f : found) poses.insert(poses.end(), f.begin(), f.end());
  std::vector<char> not_short(units.size(), 1);
  for (std::uint32_t u : short_units) not_short[u] = 0;
  std::vector<KCoverCandidate> candidates(poses.size());
  tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t k) {
    candidates[k].eye = poses[k].position;
    for (std::uint32_t u : visibility.visible_units(poses[k], &not_short))
      candidates[k].sees.push_back(static_cast<std::uint32_t>(target_of[u]));
  });
  out.candidates = static_cast<int>(poses.size());
  const std::vector<int> picks = greedy_k_cover(problem, candidates, {}, min_gain);
  const std::vector<TargetViews> after = views_after(problem, candidates, picks);
  for (std::size_t t = 0; t < after.size(); ++t)
    if (after[t].deficit(rule) == 0) out.repaired_points += problem.weight[t];
  for (int i : picks) {
    Viewpoint v;
    v.pose = poses[i];
    double best = std::numeric_limits<double>::infinity();
    for (const Viewpoint& w : viewpoints.viewpoints) {
      const double d = (w.pose.position - v.pose.position).squaredNorm();
      if (d < best) {
        best = d;
        v.subspace = w.subspace;
      }
    }
    v.seen_voxels = static_cast<int>(candidates[i].sees.size());
    out.added.push_back(v);
  }
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace fcplan
