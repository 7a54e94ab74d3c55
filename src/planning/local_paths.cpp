// Parallel local path planning (paper VI): per subspace an open path through its viewpoints with
// the boundary viewpoints as fixed ends, on the cost matrix M_L of eq. 8. The paper's +inf entries
// that pin the end become the tour solver's fixed end; its free end for the last subspace is
// solve_path with end = -1.
#include <algorithm>

#include "planning_steps.hpp"

namespace fcplan::planning_steps {
namespace {

tsp::CostMatrix matrix_over(const std::vector<int>& stops, const LegCache& legs) {
  const int n = static_cast<int>(stops.size());
  tsp::CostMatrix m(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) m(i, j) = legs.cost(stops[i], stops[j]);
  return m;
}

int index_in(const std::vector<int>& stops, int stop) {
  return static_cast<int>(std::find(stops.begin(), stops.end(), stop) - stops.begin());
}

// The solver's options with `previous` (stop ids) as the order to start from, in matrix indices.
tsp::SolverOptions starting_from(const std::vector<int>& stops, const std::vector<int>& previous,
                                 tsp::SolverOptions options) {
  options.initial_order.clear();
  for (const int stop : previous) options.initial_order.push_back(index_in(stops, stop));
  return options;
}

}  // namespace

LegCache::Pairs all_pairs(const std::vector<int>& stops) {
  LegCache::Pairs out;
  for (std::size_t i = 0; i < stops.size(); ++i)
    for (std::size_t j = i + 1; j < stops.size(); ++j) out.emplace_back(stops[i], stops[j]);
  return out;
}

LegCache::Pairs legs_of(const std::vector<int>& stops) {
  LegCache::Pairs out;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) out.emplace_back(stops[i], stops[i + 1]);
  return out;
}

std::vector<int> local_path(const SubspaceTask& task, const LegCache& legs, const tsp::SolverOptions& options,
                            const std::vector<int>& previous) {
  if (task.viewpoints.size() == 1) return task.viewpoints;
  const tsp::CostMatrix m = matrix_over(task.viewpoints, legs);
  const int first = index_in(task.viewpoints, task.first);
  const int last = task.last < 0 ? -1 : index_in(task.viewpoints, task.last);
  const tsp::TourResult r = tsp::solve_path(m, first, last, starting_from(task.viewpoints, previous, options));
  std::vector<int> order;
  for (const int i : r.order) order.push_back(task.viewpoints[i]);
  return order;
}

std::vector<int> tour_over(const std::vector<int>& stops, bool closed, const LegCache& legs,
                           const tsp::SolverOptions& options, const std::vector<int>& previous) {
  if (stops.size() == 1) return stops;
  const tsp::CostMatrix m = matrix_over(stops, legs);
  const tsp::SolverOptions o = starting_from(stops, previous, options);
  const tsp::TourResult r = closed ? tsp::solve_tour(m, 0, o) : tsp::solve_path(m, 0, -1, o);
  std::vector<int> order;
  for (const int i : r.order) order.push_back(stops[i]);
  return order;
}

double flight_cost(const std::vector<int>& stops, const LegCache& legs) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) sum += legs.cost(stops[i], stops[i + 1]);
  return sum;
}

double flight_length(const std::vector<int>& stops, const LegCache& legs) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) sum += legs.length(stops[i], stops[i + 1]);
  return sum;
}

}  // namespace fcplan::planning_steps
