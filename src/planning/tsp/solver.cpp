// The public entry points: checks, the exact search for small problems, and the transformations
// that bring every problem to a closed symmetric tour for the heuristic:
//   - asymmetric costs: node i becomes in_i and out_i joined by a fixed edge of cost 0; the arc
//     i -> j becomes the edge (out_i, in_j); in-in and out-out edges are forbidden (Jonker and
//     Volgenant's 2n transformation). A tour then alternates in/out and reads as a directed tour.
//   - open paths: a dummy node z with the fixed edges (z, start) and (z, end); with a free end, every
//     node returns to z at cost 0. The tour read from z is the path.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "fcplan/core/error.hpp"
#include "heuristic.hpp"

namespace fcplan::tsp {
namespace {

using Arc = std::pair<int, int>;

void check(const CostMatrix& cost, int start, int end, bool closed) {
  const int n = cost.size();
  std::ostringstream msg;
  if (n == 0) throw PlanningError("tour solver: the cost matrix is empty; give at least one node");
  if (start < 0 || start >= n) msg << "tour solver: start node " << start << " is out of range [0, " << n << ")";
  else if (!closed && (end < -1 || end >= n)) msg << "tour solver: end node " << end << " is out of range [0, " << n << ") (or -1 for a free end)";
  else if (!closed && end == start && n > 1) msg << "tour solver: the end node equals the start node " << start << "; use solve_tour for a closed tour";
  if (!msg.str().empty()) throw PlanningError(msg.str());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && !std::isfinite(cost(i, j))) {
        msg << "tour solver: cost(" << i << ", " << j << ") = " << cost(i, j)
            << " is not finite; give every pair a finite cost (a large one to discourage it)";
        throw PlanningError(msg.str());
      }
}

double max_abs(const CostMatrix& cost) {
  double m = 0.0;
  for (int i = 0; i < cost.size(); ++i)
    for (int j = 0; j < cost.size(); ++j)
      if (i != j) m = std::max(m, std::abs(cost(i, j)));
  return m;
}

// The typical size of a cost (the median magnitude; the largest when that is 0): gains below a
// billionth of it are rounding noise. The median, not the largest, so that one huge cost (a
// planner's unreachable pair) does not blunt the search.
double typical_cost(const CostMatrix& cost) {
  std::vector<double> all;
  all.reserve(static_cast<std::size_t>(cost.size()) * cost.size());
  for (int i = 0; i < cost.size(); ++i)
    for (int j = 0; j < cost.size(); ++j)
      if (i != j) all.push_back(std::abs(cost(i, j)));
  if (all.empty()) return 1.0;
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2), all.end());
  const double median = all[all.size() / 2];
  return median > 0.0 ? median : std::max(max_abs(cost), 1e-300);
}

// A forbidden edge costs more than any tour without one, so no accepted move ever keeps it.
double forbidden_cost(int nodes, double max_cost) { return 4.0 * nodes * (max_cost + 1.0) + 1.0; }

void set_scale(detail::SymmetricProblem& p, const CostMatrix& cost, double max_cost, int nodes) {
  p.big = forbidden_cost(nodes, max_cost);
  p.eps = 1e-9 * typical_cost(cost);
}

// A closed tour over all nodes, in travel order from an arbitrary node. `arcs` must stay in it.
// `iterations` receives the kicks spent.
// `max_cost` bounds the allowed costs (the caller's forbidden ones are forbidden_cost(n, max_cost)).
std::vector<int> closed_heuristic(const CostMatrix& cost, double m, const std::vector<Arc>& arcs,
                                  SolverOptions options, int& iterations) {
  const int n = cost.size();
  const bool symmetric = cost.is_symmetric();
  if (!symmetric) options.initial_order.clear();  // the 2n-node problem's tours are not the caller's orders
  if (options.iterations < 0)
    options.iterations = std::max(options.min_automatic_iterations, 4 * (n - static_cast<int>(!arcs.empty())));
  // A start from a given order needs a quarter of the kicks (SolverOptions::initial_order).
  if (detail::is_tour_of(options.initial_order, n)) options.iterations = (options.iterations + 3) / 4;
  if (symmetric) {
    detail::SymmetricProblem p(n);
    set_scale(p, cost, m, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) p.set(i, j, cost(i, j));
    for (const auto& [a, b] : arcs) p.fix(a, b);
    detail::IteratedResult r = detail::iterated_search(p, options);
    iterations = r.iterations;
    return std::move(r.order);
  }
  detail::SymmetricProblem p(2 * n);
  set_scale(p, cost, m, n);
  p.directed = true;
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 2 * n; ++j)
      if (i != j) p.set(i, j, p.big);
  for (int i = 0; i < n; ++i) {
    p.set(i, n + i, 0.0);
    p.fix(i, n + i);
    for (int j = 0; j < n; ++j)
      if (i != j) p.set(n + i, j, cost(i, j));
  }
  for (const auto& [a, b] : arcs) p.fix(n + a, b);
  detail::IteratedResult r = detail::iterated_search(p, options);
  iterations = r.iterations;
  const std::vector<int>& tour = r.order;
  // Read the in-nodes; the array runs either way round, the fixed edge (in_i, out_i) tells which.
  std::vector<int> order;
  for (const int v : tour)
    if (v < n) order.push_back(v);
  const auto at = std::find(tour.begin(), tour.end(), order.front()) - tour.begin();
  if (tour[(at + 1) % tour.size()] != n + order.front()) std::reverse(order.begin(), order.end());
  return order;
}

std::vector<int> rotated(std::vector<int> order, int first) {
  std::rotate(order.begin(), std::find(order.begin(), order.end(), first), order.end());
  return order;
}

bool use_exact(int n, const SolverOptions& options) {
  return n <= 3 || n <= std::min(options.exact_max_nodes, 16);
}

}  // namespace

CostMatrix::CostMatrix(int n, double fill) : n_(n), data_(static_cast<std::size_t>(n) * n, fill) {}

bool CostMatrix::is_symmetric() const {
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j)
      if ((*this)(i, j) != (*this)(j, i)) return false;
  return true;
}

double order_cost(const CostMatrix& cost, const std::vector<int>& order, bool closed) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < order.size(); ++i) sum += cost(order[i], order[i + 1]);
  if (closed && order.size() > 1) sum += cost(order.back(), order.front());
  return sum;
}

TourResult solve_tour(const CostMatrix& cost, int start, const SolverOptions& options) {
  check(cost, start, -1, true);
  TourResult r;
  if (use_exact(cost.size(), options)) {
    r.order = detail::held_karp(cost, start, -1, true);
    r.exact = true;
  } else {
    r.order = rotated(closed_heuristic(cost, max_abs(cost), {}, options, r.iterations), start);
  }
  r.cost = order_cost(cost, r.order, true);
  return r;
}

TourResult solve_path(const CostMatrix& cost, int start, int end, const SolverOptions& options) {
  check(cost, start, end, false);
  const int n = cost.size();
  TourResult r;
  if (use_exact(n, options)) {
    r.order = detail::held_karp(cost, start, end, false);
    r.exact = true;
    r.cost = order_cost(cost, r.order, false);
    return r;
  }
  // The dummy node z = n. Its forbidden edges cost more than any path, so they are never used.
  const double m = max_abs(cost);
  const double big = forbidden_cost(n + 1, m);
  CostMatrix with_dummy(n + 1, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) with_dummy(i, j) = cost(i, j);
  const bool symmetric = cost.is_symmetric();
  for (int x = 0; x < n; ++x) {
    if (symmetric) {  // z touches start and end, or (free end) anyone at cost 0
      const double c = end < 0 || x == start || x == end ? 0.0 : big;
      with_dummy(n, x) = with_dummy(x, n) = c;
    } else {  // z -> start only; end -> z only, or (free end) anyone -> z
      with_dummy(n, x) = x == start ? 0.0 : big;
      with_dummy(x, n) = end < 0 || x == end ? 0.0 : big;
    }
  }
  std::vector<Arc> arcs{{n, start}};
  if (end >= 0) arcs.emplace_back(end, n);
  SolverOptions with_z = options;  // a path to start from becomes the tour z, path...
  const std::vector<int>& init = options.initial_order;
  if (!init.empty() && init.front() == start && (end < 0 || init.back() == end))
    with_z.initial_order.insert(with_z.initial_order.begin(), n);
  else
    with_z.initial_order.clear();
  std::vector<int> order = rotated(closed_heuristic(with_dummy, m, arcs, with_z, r.iterations), n);
  if (order[1] != start) std::reverse(order.begin() + 1, order.end());  // symmetric: either way round
  order.erase(order.begin());
  r.order = std::move(order);
  r.cost = order_cost(cost, r.order, false);
  return r;
}

}  // namespace fcplan::tsp
