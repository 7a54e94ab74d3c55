// The iterated search: descend, kick, descend again, keep the tour if it is no longer.
// The kick is a double bridge (segments A B C D become A D C B: four edges change at once, which
// no sequential move of the descent can undo in one step) on three short consecutive segments (at
// most 25 nodes each) at a random place, so that the descent after it stays local and cheap (the
// "segment" variant of Johnson and McGeoch). Cuts fall only on edges that are not fixed. At most 25
// measured best per CPU second on the TSPLIB set (12 and 50 were both worse).
#include <algorithm>
#include <chrono>
#include <random>

#include "heuristic.hpp"
#include "local_search.hpp"

namespace fcplan::tsp::detail {
namespace {

// A uniform-enough draw in [0, n) that is the same on every platform (std::uniform_int_distribution
// is not specified bit for bit).
int draw(std::mt19937_64& rng, int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); }

// Applies a segment-local double bridge; returns its change of length, or 0 when the drawn cuts do
// not fit (the kick is skipped). `touched` receives the eight end nodes.
double double_bridge(const SymmetricProblem& p, ArrayTour& t, std::mt19937_64& rng, std::vector<int>& touched) {
  const int n = t.size();
  const int max_len = std::max(1, std::min(25, (n - 2) / 3));
  const auto cut_ok = [&](int pos) { return !p.is_fixed(t.at(pos % n), t.at((pos + 1) % n)); };
  // cut[k]: the segment boundary lies between positions cut[k] and cut[k] + 1 (unwrapped).
  int cut[4];
  cut[0] = draw(rng, n);
  for (int k = 1; k < 4; ++k) cut[k] = cut[k - 1] + 1 + draw(rng, max_len);
  for (int k = 0; k < 4; ++k) {
    if (k > 0) cut[k] = std::max(cut[k], cut[k - 1] + 1);
    while (!cut_ok(cut[k]) && cut[k] - cut[0] < n) ++cut[k];
  }
  if (cut[3] - cut[0] >= n - 1) return 0.0;
  std::vector<int> seg[3];
  for (int k = 0; k < 3; ++k)
    for (int q = cut[k] + 1; q <= cut[k + 1]; ++q) seg[k].push_back(t.at(q % n));
  const int a = t.at(cut[0] % n), e = t.at((cut[3] + 1) % n);
  const std::vector<int>&b = seg[0], &c = seg[1], &d = seg[2];
  const double before = p(a, b.front()) + p(b.back(), c.front()) + p(c.back(), d.front()) + p(d.back(), e);
  const double after = p(a, d.front()) + p(d.back(), c.front()) + p(c.back(), b.front()) + p(b.back(), e);
  std::vector<int> window(d);
  window.insert(window.end(), c.begin(), c.end());
  window.insert(window.end(), b.begin(), b.end());
  t.write((cut[0] + 1) % n, window);
  touched = {a, b.front(), b.back(), c.front(), c.back(), d.front(), d.back(), e};
  return after - before;
}

}  // namespace

bool is_tour_of(const std::vector<int>& order, int n) {
  if (static_cast<int>(order.size()) != n) return false;
  std::vector<char> seen(n, 0);
  for (const int v : order) {
    if (v < 0 || v >= n || seen[v]) return false;
    seen[v] = 1;
  }
  return true;
}

IteratedResult iterated_search(const SymmetricProblem& p, const SolverOptions& options) {
  LocalSearch search(p, options.neighbours);
  ArrayTour tour(is_tour_of(options.initial_order, p.n) ? options.initial_order
                                                        : greedy_edge_tour(p, search.neighbours()));
  search.activate_all();
  search.descend_simple(tour);
  search.activate_all();
  search.descend_lk(tour);
  double length = tour_length(p, tour.order());

  const int budget = std::max(options.iterations, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    if (options.time_limit_s <= 0.0) return false;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.time_limit_s;
  };
  std::mt19937_64 rng(options.seed);
  std::vector<int> touched, saved;
  IteratedResult result;
  // Fewer than 5 nodes leave no room for four segments; there 2-opt reaches every tour anyway.
  for (int it = 0; it < budget && p.n >= 5; ++it) {
    if ((it & 15) == 0 && out_of_time()) break;
    ++result.iterations;
    saved = tour.order();
    const double delta = double_bridge(p, tour, rng, touched);
    if (touched.empty()) continue;
    for (const int c : touched) search.activate(c);
    touched.clear();
    const double candidate = length + delta - search.descend_lk(tour);
    if (candidate <= length) length = candidate;
    else tour = ArrayTour(saved);
  }
  result.order = tour.order();
  return result;
}

}  // namespace fcplan::tsp::detail
