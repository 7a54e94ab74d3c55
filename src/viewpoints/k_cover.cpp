#include "fcplan/viewpoints/k_cover.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "fcplan/core/angles.hpp"

namespace fcplan {
namespace {

// Two directions differ by at least the angle when their cosine is at most its cosine.
bool apart(const Vec3& a, const Vec3& b, const MultiViewRule& rule) {
  return a.dot(b) <= std::cos(deg2rad(rule.min_angle_deg)) + 1e-12;
}

}  // namespace

int TargetViews::deficit(const MultiViewRule& rule) const {
  return std::max(0, rule.k - count) + (rule.angle_applies() && !angle_met ? 1 : 0);
}

int TargetViews::deficit_with(const Vec3& d, const MultiViewRule& rule) const {
  bool met = angle_met;
  if (rule.angle_applies() && !met)
    for (const Vec3& e : directions)
      if (apart(d, e, rule)) {
        met = true;
        break;
      }
  return std::max(0, rule.k - count - 1) + (rule.angle_applies() && !met ? 1 : 0);
}

void TargetViews::add(const Vec3& d, const MultiViewRule& rule) {
  ++count;
  if (!rule.angle_applies() || angle_met) return;
  for (const Vec3& e : directions)
    if (apart(d, e, rule)) {
      angle_met = true;
      std::vector<Vec3>().swap(directions);
      return;
    }
  if (static_cast<int>(directions.size()) < kKeptDirections) directions.push_back(d);
}

std::vector<TargetViews> views_after(const KCoverProblem& problem, const std::vector<KCoverCandidate>& candidates,
                                     const std::vector<int>& chosen) {
  std::vector<TargetViews> views = problem.prior;
  views.resize(problem.targets.size());
  for (int i : chosen)
    for (std::uint32_t t : candidates[i].sees) views[t].add(view_direction(problem.targets[t], candidates[i].eye), problem.rule);
  return views;
}

std::vector<int> greedy_k_cover(const KCoverProblem& problem, const std::vector<KCoverCandidate>& candidates,
                                const std::function<void(int, std::vector<char>&)>& excludes, std::uint64_t min_gain) {
  const MultiViewRule& rule = problem.rule;
  const auto weight = [&](std::uint32_t t) -> std::uint64_t { return problem.weight.empty() ? 1 : problem.weight[t]; };
  std::vector<TargetViews> views = views_after(problem, candidates, {});
  const auto gain = [&](int i) {
    std::uint64_t g = 0;
    for (std::uint32_t t : candidates[i].sees) {
      const int now = views[t].deficit(rule);
      if (now == 0) continue;
      g += weight(t) * static_cast<std::uint64_t>(now - views[t].deficit_with(view_direction(problem.targets[t], candidates[i].eye), rule));
    }
    return g;
  };
  // Max-heap on (gain, lower index first).
  using Entry = std::pair<std::uint64_t, int>;
  const auto worse = [](const Entry& a, const Entry& b) { return a.first != b.first ? a.first < b.first : a.second > b.second; };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> heap(worse);
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i)
    if (const auto g = gain(i); g > 0) heap.emplace(g, i);
  std::vector<char> out_of_play(candidates.size(), 0);
  std::vector<int> picks;
  while (!heap.empty()) {
    const auto [key, i] = heap.top();
    heap.pop();
    if (out_of_play[i]) continue;
    const std::uint64_t g = gain(i);
    if (g != key) {
      if (g > 0) heap.emplace(g, i);
      continue;
    }
    if (g < min_gain) break;
    picks.push_back(i);
    out_of_play[i] = 1;
    for (std::uint32_t t : candidates[i].sees) views[t].add(view_direction(problem.targets[t], candidates[i].eye), rule);
    if (excludes) excludes(i, out_of_play);
  }

  // Prune: from the last pick back, drop a pick when the other kept picks leave every target it
  // sees with the deficit all of them leave.
  std::vector<std::vector<int>> seen_by(problem.targets.size());
  for (int i : picks)
    for (std::uint32_t t : candidates[i].sees) seen_by[t].push_back(i);
  std::vector<char> kept(candidates.size(), 0);
  for (int i : picks) kept[i] = 1;
  const auto views_of = [&](std::uint32_t t, int without) {
    TargetViews v = t < problem.prior.size() ? problem.prior[t] : TargetViews{};
    for (int j : seen_by[t])
      if (kept[j] && j != without) v.add(view_direction(problem.targets[t], candidates[j].eye), rule);
    return v;
  };
  for (auto k = picks.rbegin(); k != picks.rend(); ++k) {
    const int i = *k;
    bool redundant = true;
    for (std::uint32_t t : candidates[i].sees)
      if (views_of(t, i).deficit(rule) != views_of(t, -1).deficit(rule)) {
        redundant = false;
        break;
      }
    if (redundant) kept[i] = 0;
  }
  std::vector<int> out;
  for (int i : picks)
    if (kept[i]) out.push_back(i);
  return out;
}

}  // namespace fcplan
