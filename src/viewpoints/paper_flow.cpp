// The paper's selection of viewpoints (V-C): the initial viewpoints of eq. 3 along the sampling rays
// of seed units, assignment of each unit to the richest viewpoint that sees it, the
// gravitation-like pose updates (eq. 4-5), then new viewpoints for what no active viewpoint sees,
// repeated; optionally a greedy set cover over every pose evaluated at the end.
#include "generator.hpp"

#include <tbb/parallel_for.h>

namespace fcplan::detail {

// Computes the seen sets of pool entries [first, end) in parallel.
void Generator::evaluate_from(std::size_t first) {
  std::vector<Pose> poses;
  for (std::size_t i = first; i < pool_.size(); ++i) poses.push_back(pool_[i].pose);
  auto seen = visibility_.visible_units(poses);
  for (std::size_t i = first; i < pool_.size(); ++i) {
    pool_[i].seen = std::move(seen[i - first]);
    if (facing_only_[i])
      std::erase_if(pool_[i].seen, [&](std::uint32_t u) { return !faces(u, pool_[i].pose.position); });
  }
  evaluated_ += static_cast<int>(pool_.size() - first);
}

void Generator::record(ViewpointResult& out, const std::string& name, const std::vector<int>& set,
                       Clock::time_point t) {
  out.steps.push_back({name, static_cast<int>(set.size()), covered_points(pool_, set, units_), evaluated_, 0, ms_since(t)});
  evaluated_ = 0;
}

// Eq. 3 along the sampling rays of the seed units; unsafe poses are rejected.
void Generator::initial_viewpoints(std::vector<int>& fresh) {
  const std::vector<char> all(units_.size(), 1);
  for (std::uint32_t u : seed_units(units_, points_, ray_direction_, all, seed_spacing())) {
    const Pose pose = pose_looking_back(points_[units_.rep(u)], ray_direction_[u], *config_.viewpoints.distance_m, camera_);
    if (!safety_.safe(pose.position)) continue;
    fresh.push_back(static_cast<int>(pool_.size()));
    pool_.push_back({pose, subspace_of(u), {}});
    facing_only_.push_back(0);
  }
  evaluate_from(pool_.size() - fresh.size());
}

// V-C on the fresh viewpoints: assignment of the open units, then the gravitation-like updates.
// Returns the viewpoints left active (pool indices; moved ones are new pool entries).
std::vector<int> Generator::update_poses(const std::vector<int>& fresh, const std::vector<char>& open,
                                         ViewpointResult& out, const char* assigned_name, const char* moved_name) {
  auto t = Clock::now();
  std::vector<Candidate> working;
  for (int i : fresh) working.push_back(pool_[i]);
  const std::vector<UnitSet> assigned = assign_units(working, units_, open);
  std::vector<int> kept;
  for (std::size_t k = 0; k < fresh.size(); ++k)
    if (!assigned[k].empty()) kept.push_back(fresh[k]);
  if (assigned_name) record(out, assigned_name, kept, t);
  if (!config_.viewpoints.gravitation) return kept;

  t = Clock::now();
  const double r_q = camera_.max_range() * std::min(camera_.tan_half_hfov(), camera_.tan_half_vfov());  // eq. 5
  const GravitationResult g = gravitate(working, assigned, units_, points_, safety_, camera_, r_q);
  std::vector<int> active;
  const std::size_t first = pool_.size();
  for (int k : g.active) {
    if (g.moved[k]) {
      active.push_back(static_cast<int>(pool_.size()));
      pool_.push_back({working[k].pose, working[k].subspace, {}});
      facing_only_.push_back(facing_only_[fresh[k]]);
    } else {
      active.push_back(fresh[k]);
    }
  }
  evaluate_from(first);
  if (moved_name) record(out, moved_name, active, t);
  return active;
}

void Generator::run_paper(ViewpointResult& out) {
  auto t = Clock::now();
  std::vector<int> fresh;
  initial_viewpoints(fresh);
  record(out, "initial viewpoints (eq. 3)", fresh, t);
  std::vector<int> active =
      update_poses(fresh, std::vector<char>(units_.size(), 1), out, "assignment (V-C)", "gravitation (V-C)");

  // Repeat for what no active viewpoint sees, with seeds ever closer together.
  int spacing = seed_spacing();
  for (int round = 1; round <= config_.viewpoints.advanced.update_rounds; ++round) {
    t = Clock::now();
    std::vector<char> uncovered;
    covered_points(pool_, active, units_, &uncovered);
    bool any = false;
    for (auto& c : uncovered) any |= (c = !c) != 0;
    if (!any) break;
    std::vector<Pose> poses;
    std::vector<int> subspaces;
    std::vector<char> closer;
    sample_uncovered(uncovered, spacing, poses, subspaces, closer);
    spacing = std::max(1, spacing / 2);
    if (poses.empty()) {
      if (spacing == 1) break;
      continue;
    }
    fresh.clear();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      fresh.push_back(static_cast<int>(pool_.size()));
      pool_.push_back({poses[k], subspaces[k], {}});
      facing_only_.push_back(closer[k]);
    }
    evaluate_from(pool_.size() - poses.size());
    const std::vector<int> added = update_poses(fresh, uncovered, out, nullptr, nullptr);
    active.insert(active.end(), added.begin(), added.end());
    record(out, "uncovered round " + std::to_string(round) + " (V-C)", active, t);
  }
  std::vector<int> chosen = active;
  if (config_.viewpoints.set_cover) {
    t = Clock::now();
    chosen = greedy_set_cover(pool_, units_, static_cast<std::uint32_t>(config_.viewpoints.advanced.min_gain_points));
    record(out, "set cover over all poses", chosen, t);
  }
  std::vector<Candidate> final_set;
  for (int i : chosen) final_set.push_back(pool_[i]);
  finish(final_set, assign_units(final_set, units_, std::vector<char>(units_.size(), 1)), out);
}

}  // namespace fcplan::detail
