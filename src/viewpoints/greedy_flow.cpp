// The default choice of viewpoints: a lazy greedy set cover (lazy_cover.hpp) over a pool of
// candidate poses, for seed units spread over the surface: the paper's initial viewpoint along the
// unit's sampling ray (eq. 3) and one along the unit's surface normal, at distance D. Then repair
// rounds sample new poses for what no pool pose sees (as V-C's last step does), and picks made
// redundant by later ones are dropped.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "generator.hpp"

namespace fcplan::detail {

void Generator::candidate_pool(const std::vector<char>& include, int spacing, std::vector<Pose>& poses,
                               std::vector<int>& subspaces) const {
  const std::vector<std::uint32_t> seeds = seed_units(units_, points_, seeding_directions(include), include, spacing);
  constexpr int kPerSeed = 3;
  std::vector<std::array<Pose, kPerSeed>> found(seeds.size());
  std::vector<int> count(seeds.size(), 0);
  const double distance = *config_.viewpoints.distance_m;
  tbb::parallel_for(std::size_t{0}, seeds.size(), [&](std::size_t k) {
    const std::uint32_t u = seeds[k];
    const Vec3& target = points_[units_.rep(u)];
    const Vec3& ray = ray_direction_[u];
    Vec3 normal = units_.normal(u);
    if (!ray.isZero() && normal.dot(ray) < 0.0) normal = -normal;
    std::array<Vec3, kPerSeed> directions;
    int n = 0;
    if (!ray.isZero()) directions[n++] = ray;  // eq. 3
    directions[n++] = normal;
    if (ray.isZero() || config_.viewpoints.advanced.both_sides) directions[n++] = -normal;  // no skeleton to tell the outside
    for (int d = 0; d < n; ++d) {
      const Pose pose = pose_looking_back(target, directions[d], distance, camera_);
      if (safety_.safe(pose.position) && visibility_.sees_unit(pose, u)) found[k][count[k]++] = pose;
    }
  });
  for (std::size_t k = 0; k < seeds.size(); ++k)
    for (int d = 0; d < count[k]; ++d) {
      poses.push_back(found[k][d]);
      subspaces.push_back(subspace_of(seeds[k]));
    }
}

void Generator::run_greedy(ViewpointResult& out) {
  auto t = Clock::now();
  std::vector<Pose> poses;
  std::vector<int> subspaces;
  int spacing = seed_spacing();
  candidate_pool(std::vector<char>(units_.size(), 1), spacing, poses, subspaces);
  LazyCover cover(visibility_, config_.viewpoints.advanced.greedy_tolerance);
  cover.set_max_evaluations_per_pick(config_.viewpoints.advanced.max_evaluations_per_pick);
  cover.add(poses, subspaces);
  out.steps.push_back({"candidate poses (eq. 3 and normals)", static_cast<int>(poses.size()), 0, 0, 0, ms_since(t)});

  const auto min_gain = static_cast<std::uint64_t>(config_.viewpoints.advanced.min_gain_points);
  // The coverage target in points (no limit at 1: min_gain_points alone stops the cover).
  const double target_share = config_.viewpoints.coverage_target;
  const std::uint64_t target =
      target_share >= 1.0 ? ~std::uint64_t{0}
                          : static_cast<std::uint64_t>(std::ceil(target_share * static_cast<double>(units_.point_count())));
  int evaluations = 0, refreshes = 0, stopped = 0, capped = 0;
  long long walks = 0;
  auto step = [&](const std::string& name, Clock::time_point since) {
    out.steps.push_back({name, static_cast<int>(cover.picks().size()), cover.covered_points(),
                         cover.evaluations() - evaluations, cover.bound_refreshes() - refreshes, ms_since(since),
                         cover.walks() - walks, cover.early_stops() - stopped, cover.capped_picks() - capped});
    capped = cover.capped_picks();
    evaluations = cover.evaluations();
    refreshes = cover.bound_refreshes();
    walks = cover.walks();
    stopped = cover.early_stops();
  };
  t = Clock::now();
  // Densify where it is needed: when the cover reaches each share, poses for seeds twice as close
  // among the units still uncovered join the pool.
  static constexpr double kDensifyAt[] = {0.80, 0.95};
  for (double share : kDensifyAt) {
    if (spacing == 1) break;
    cover.run(min_gain, std::min(target, static_cast<std::uint64_t>(share * units_.point_count())));
    spacing /= 2;
    std::vector<char> uncovered = cover.covered();
    for (auto& c : uncovered) c = !c;
    poses.clear();
    subspaces.clear();
    candidate_pool(uncovered, spacing, poses, subspaces);
    cover.add(poses, subspaces);
  }
  cover.run(min_gain, target);
  step("lazy greedy set cover", t);

  // Repair: new poses for units that no pose of the pool sees, seeds ever closer together.
  for (int round = 1; round <= config_.viewpoints.advanced.update_rounds; ++round) {
    t = Clock::now();
    std::vector<char> uncovered = cover.covered();
    bool any = false;
    for (auto& c : uncovered) any |= (c = !c) != 0;
    if (!any || cover.covered_points() >= target) break;
    poses.clear();
    subspaces.clear();
    std::vector<char> closer;
    sample_uncovered(uncovered, spacing, poses, subspaces, closer);
    spacing = std::max(1, spacing / 2);
    if (poses.empty() && spacing == 1) break;
    cover.add(poses, subspaces, [&](std::size_t k, std::uint32_t u) { return !closer[k] || faces(u, poses[k].position); });
    cover.run(min_gain, target);
    step("repair round " + std::to_string(round), t);
  }
  out.pick_gains = cover.gains();
  t = Clock::now();
  cover.prune();
  step("prune redundant picks", t);

  // Credit each covered unit to the first kept pick whose set holds it.
  std::vector<Candidate> chosen;
  std::vector<UnitSet> credited;
  std::vector<char> credit_taken(units_.size(), 0);
  for (int i : cover.picks()) {
    chosen.push_back(cover.candidate(i));
    UnitSet mine;
    for (std::uint32_t u : chosen.back().seen)
      if (!credit_taken[u]) {
        credit_taken[u] = 1;
        mine.push_back(u);
      }
    credited.push_back(std::move(mine));
  }
  finish(chosen, credited, out);
}

}  // namespace fcplan::detail
