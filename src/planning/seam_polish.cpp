// Seam polishing: the local paths are optimal inside each subspace, and Algorithm 2 repairs the
// flight around the skeleton's joints, but a seam between consecutive subspaces can lie anywhere
// (a subspace's last viewpoint far from the next one's first) and joint radii rarely reach the
// viewpoints, which stand D metres off the surface. This pass runs 2-opt over the whole flight
// with neighbour lists: for each edge (s[a], s[a+1]) and each of the k viewpoints nearest either
// end, the one reversal that would join them is tried, O(1) on cached costs; a move is kept when the
// flight's cost (eq. 8) drops and its length does not grow, exactly as Algorithm 2 accepts; then
// Or-opt moves runs of one to three stops next to a near viewpoint, either way round. Passes
// repeat until none improves. Deterministic: no random draws, a fixed visiting order. Blocked legs
// keep their lower bound until a move that looks improving needs them; then A* runs (lazy search)
// and the move is judged again on exact costs.
#include <algorithm>
#include <chrono>

#include "fcplan/geometry/kdtree.hpp"
#include "planning_steps.hpp"

namespace fcplan::planning_steps {

void polish_seams(std::vector<int>& stops, bool fixed_end, const std::vector<Viewpoint>& viewpoints, LegCache& legs,
                  int neighbours, int max_passes, bool lazy, PlanningStats& stats, double& search_ms) {
  const int m = static_cast<int>(stops.size());
  if (m < 4 || viewpoints.empty() || neighbours <= 0) return;
  const int hi = fixed_end ? m - 2 : m - 1;  // the last position a reversal may reach
  constexpr int kNone = -2;                  // no stop (beyond a free end)
  constexpr double eps = 1e-9;
  // Lazy: the straight segment only, A* when a move needs the leg; else A* for every blocked pair.
  const auto prepare = [&](const LegCache::Pairs& pairs) {
    if (lazy) return legs.check(pairs);
    const auto t0 = std::chrono::steady_clock::now();
    legs.search(pairs);
    search_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<int> pos = positions_in(stops, viewpoints.size());
  const KdTree tree = viewpoint_tree(viewpoints);
  const auto near_of = [&](int stop) {
    std::vector<int> out;
    for (const Neighbour& nb : tree.knn(legs.position(stop), static_cast<std::size_t>(neighbours) + 1))
      if (static_cast<int>(nb.index) != stop) out.push_back(static_cast<int>(nb.index));
    return out;
  };
  std::vector<std::vector<int>> near(viewpoints.size());
  for (int v = 0; v < static_cast<int>(viewpoints.size()); ++v) near[v] = near_of(v);
  const std::vector<int> near_start = near_of(kStart);
  const auto& candidates = [&](int stop) -> const std::vector<int>& { return stop == kStart ? near_start : near[stop]; };

  // The reversal of s[a+1 .. b] (a + 2 <= b <= hi): new edges (s[a], s[b]) and (s[a+1], s[b+1]).
  const auto try_move = [&](int a, int b) {
    if (b < a + 2 || b > hi) return false;
    const LegCache::Pairs added = reversal_pairs(stops, a, b);
    prepare(added);
    if (!reversal_delta(stops, a, b, legs).accepted()) return false;
    if (search_bounded(added, legs, search_ms) && !reversal_delta(stops, a, b, legs).accepted()) return false;
    apply_reversal(stops, pos, a, b);
    ++stats.polish_moves;
    return true;
  };

  // Or-opt: the segment s[i .. j] (1 to 3 stops) moved between s[k] and s[k+1], either way round,
  // for k next to a viewpoint near the segment's ends.
  const auto cost_or0 = [&](int x, int y) { return y == kNone || x == kNone ? 0.0 : legs.cost(x, y); };
  const auto length_or0 = [&](int x, int y) { return y == kNone || x == kNone ? 0.0 : legs.length(x, y); };
  const auto try_segment = [&](int i, int j, int k) {
    if (k < 0 || (k >= i - 1 && k <= j) || (fixed_end && k >= m - 1)) return false;
    const int p = stops[i - 1], n = j + 1 < m ? stops[j + 1] : kNone;
    const int u = stops[k], w = k + 1 < m ? stops[k + 1] : kNone;
    const int first = stops[i], last = stops[j];
    LegCache::Pairs added{{u, first}, {u, last}};
    if (n != kNone) added.emplace_back(p, n);
    if (w != kNone) added.insert(added.end(), {{last, w}, {first, w}});
    prepare(added);
    int best = 0;  // 1 forward, 2 reversed
    const auto judge = [&] {
      best = 0;
      const double rc = (n != kNone ? legs.cost(p, n) : 0.0) - legs.cost(p, first) - cost_or0(last, n) - cost_or0(u, w);
      const double rl = (n != kNone ? legs.length(p, n) : 0.0) - legs.length(p, first) - length_or0(last, n) - length_or0(u, w);
      const double fc = rc + legs.cost(u, first) + cost_or0(last, w), fl = rl + legs.length(u, first) + length_or0(last, w);
      const double bc = rc + legs.cost(u, last) + cost_or0(first, w), bl = rl + legs.length(u, last) + length_or0(first, w);
      double gain = -eps;
      if (fc < gain && fl <= eps) best = 1, gain = fc;
      if (bc < gain && bl <= eps) best = 2;
      return best != 0;
    };
    // Judged again after each search until the chosen way round uses exact legs only: exact costs
    // can turn the choice from forward to reversed, whose legs may still be lower bounds (a blocked
    // straight segment would then reach the flight as it is).
    while (true) {
      if (!judge()) return false;
      LegCache::Pairs used{{u, best == 1 ? first : last}};
      if (n != kNone) used.emplace_back(p, n);
      if (w != kNone) used.emplace_back(best == 1 ? last : first, w);
      if (!search_bounded(used, legs, search_ms)) break;
    }
    std::vector<int> segment(stops.begin() + i, stops.begin() + j + 1);
    if (best == 2) std::reverse(segment.begin(), segment.end());
    std::vector<int> next;
    next.reserve(stops.size());
    for (int q = 0; q < m; ++q) {
      if (q >= i && q <= j) continue;
      next.push_back(stops[q]);
      if (q == k) next.insert(next.end(), segment.begin(), segment.end());
    }
    stops.swap(next);
    for (int q = 0; q < m; ++q)
      if (stops[q] != kStart) pos[stops[q]] = q;
    ++stats.polish_moves;
    return true;
  };

  for (int pass = 0; pass < max_passes; ++pass) {
    ++stats.polish_passes;
    bool improved = false;
    for (int a = 0; a + 1 < m; ++a) {
      for (const int c : candidates(stops[a])) {  // join s[a] to c: b = pos[c]
        if (try_move(a, pos[c])) improved = true;
      }
      if (a + 1 >= m) break;
      for (const int c : candidates(stops[a + 1])) {  // join s[a+1] to c: c = s[b+1]
        if (pos[c] >= 1 && try_move(a, pos[c] - 1)) improved = true;
      }
    }
    for (int len = 1; len <= 3; ++len)
      for (int i = 1; i + len - 1 <= hi; ++i) {
        const int j = i + len - 1;
        bool moved = false;
        for (const int end : {stops[i], stops[j]}) {
          if (end == kStart || moved) continue;
          for (const int c : candidates(end)) {
            if (moved) break;
            moved = try_segment(i, j, pos[c]) || try_segment(i, j, pos[c] - 1);
          }
        }
        improved = improved || moved;
      }
    if (!improved) break;
  }
}

}  // namespace fcplan::planning_steps
