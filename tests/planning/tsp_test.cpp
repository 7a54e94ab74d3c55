// The tour solver against oracles: brute force over every permutation (at most 10 nodes), and the
// exact dynamic programming for the heuristic on up to 16 nodes. Fixed seeds throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "fcplan/core/error.hpp"
#include "fcplan/planning/tsp/tsp.hpp"

namespace fcplan::tsp {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Random costs: Euclidean points (symmetric) or independent draws (asymmetric).
CostMatrix random_costs(int n, bool symmetric, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CostMatrix c(n);
  std::vector<std::array<double, 2>> pts(n);
  for (auto& p : pts) p = {uniform(rng, 0, 100), uniform(rng, 0, 100)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      if (symmetric) c(i, j) = std::hypot(pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]);
      else c(i, j) = uniform(rng, 1, 100);
    }
  return c;
}

enum class Mode { closed, fixed_end, free_end };

// The best cost over every order of the nodes that starts at `start` (and ends at `end`).
double brute_force(const CostMatrix& c, int start, int end, Mode mode) {
  std::vector<int> rest;
  for (int v = 0; v < c.size(); ++v) {
    if (v != start && !(mode == Mode::fixed_end && v == end)) rest.push_back(v);
  }
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<int> order{start};
    order.insert(order.end(), rest.begin(), rest.end());
    if (mode == Mode::fixed_end && c.size() > 1) order.push_back(end);
    best = std::min(best, order_cost(c, order, mode == Mode::closed));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

// A valid answer: every node once, the start first, the fixed end last, the cost as claimed.
void expect_valid(const CostMatrix& c, const TourResult& r, int start, int end, Mode mode) {
  ASSERT_EQ(static_cast<int>(r.order.size()), c.size());
  std::vector<int> sorted = r.order;
  std::sort(sorted.begin(), sorted.end());
  for (int v = 0; v < c.size(); ++v) {
    ASSERT_EQ(sorted[v], v) << "node " << v << " missing or repeated";
  }
  EXPECT_EQ(r.order.front(), start);
  if (mode == Mode::fixed_end) {
    EXPECT_EQ(r.order.back(), end);
  }
  EXPECT_NEAR(r.cost, order_cost(c, r.order, mode == Mode::closed), 1e-9);
}

TourResult solve(const CostMatrix& c, int start, int end, Mode mode, const SolverOptions& o) {
  return mode == Mode::closed ? solve_tour(c, start, o) : solve_path(c, start, mode == Mode::fixed_end ? end : -1, o);
}

// Every problem of 1..10 nodes, symmetric and not, closed and open, is solved exactly both by the
// default solver (dynamic programming) and by the heuristic alone.
TEST(TourSolver, ExactOnSmallProblemsAgainstBruteForce) {
  SolverOptions heuristic;
  heuristic.exact_max_nodes = 0;
  for (int n = 1; n <= 10; ++n)
    for (const bool symmetric : {true, false})
      for (const Mode mode : {Mode::closed, Mode::fixed_end, Mode::free_end})
        for (std::uint64_t seed = 1; seed <= (n <= 8 ? 3u : 1u); ++seed) {
          if (mode == Mode::fixed_end && n < 2) continue;
          const CostMatrix c = random_costs(n, symmetric, 1000 * n + seed);
          const int start = static_cast<int>(seed % n), end = (start + 1 + static_cast<int>(seed) % std::max(n - 1, 1)) % n;
          const double best = brute_force(c, start, end, mode);
          SCOPED_TRACE(testing::Message() << "n=" << n << " symmetric=" << symmetric << " mode=" << int(mode)
                                          << " seed=" << seed);
          const TourResult exact = solve(c, start, end, mode, {});
          expect_valid(c, exact, start, end, mode);
          EXPECT_TRUE(exact.exact);
          EXPECT_NEAR(exact.cost, best, 1e-9);
          if (n >= 4) {
            const TourResult h = solve(c, start, end, mode, heuristic);
            expect_valid(c, h, start, end, mode);
            EXPECT_FALSE(h.exact);
            EXPECT_NEAR(h.cost, best, 1e-9);
          }
        }
}

// The heuristic finds the optimum of problems of 13-16 nodes (dynamic programming as the oracle).
TEST(TourSolver, HeuristicMatchesDynamicProgrammingUpTo16Nodes) {
  SolverOptions exact, heuristic;
  exact.exact_max_nodes = 16;
  heuristic.exact_max_nodes = 0;
  for (int n = 13; n <= 16; ++n)
    for (const bool symmetric : {true, false})
      for (const Mode mode : {Mode::closed, Mode::fixed_end, Mode::free_end}) {
        const CostMatrix c = random_costs(n, symmetric, 77 * n + symmetric);
        const int start = n / 3, end = n - 1;
        SCOPED_TRACE(testing::Message() << "n=" << n << " symmetric=" << symmetric << " mode=" << int(mode));
        const TourResult opt = solve(c, start, end, mode, exact);
        ASSERT_TRUE(opt.exact);
        const TourResult h = solve(c, start, end, mode, heuristic);
        expect_valid(c, h, start, end, mode);
        EXPECT_NEAR(h.cost, opt.cost, 1e-9);
      }
}

// Costs far apart in size (the planner's costs are seconds; a few are long detours).
TEST(TourSolver, OpenPathOnLargerAsymmetricProblemIsValidAndDeterministic) {
  CostMatrix c = random_costs(60, false, 5);
  for (int j = 1; j < 60; j += 7) c(3, j) = 1e6;  // expensive arcs must be avoided, not forbidden
  SolverOptions o;
  o.seed = 9;
  const TourResult a = solve_path(c, 3, 17, o);
  const TourResult b = solve_path(c, 3, 17, o);
  expect_valid(c, a, 3, 17, Mode::fixed_end);
  EXPECT_EQ(a.order, b.order);
  EXPECT_LT(a.cost, 1e6);
  EXPECT_GT(a.iterations, 0);
}

// A warm start: from a solved order with no kicks the descent has nothing to improve, so the
// answer is that order's cost; from a poor order (nodes in index order) with no kicks it is a local
// optimum no longer than that order; an order that is not one of the problem (a node missing, the
// wrong start or end) is ignored, and the answer is still valid.
TEST(TourSolver, StartsFromAGivenOrderWhenItIsOne) {
  const CostMatrix c = random_costs(60, true, 21);
  for (const Mode mode : {Mode::closed, Mode::fixed_end, Mode::free_end}) {
    SolverOptions o;
    o.seed = 4;
    const TourResult solved = solve(c, 0, 59, mode, o);
    SolverOptions warm;
    warm.iterations = 0;
    warm.initial_order = solved.order;
    const TourResult again = solve(c, 0, 59, mode, warm);
    expect_valid(c, again, 0, 59, mode);
    EXPECT_NEAR(again.cost, solved.cost, 1e-9);
    std::vector<int> poor(60);
    std::iota(poor.begin(), poor.end(), 0);
    warm.initial_order = poor;
    const TourResult repaired = solve(c, 0, 59, mode, warm);
    expect_valid(c, repaired, 0, 59, mode);
    EXPECT_LT(repaired.cost, order_cost(c, poor, mode == Mode::closed));
    for (std::vector<int> bad : {std::vector<int>(poor.begin(), poor.end() - 1), std::vector<int>(poor.rbegin(), poor.rend())}) {
      warm.initial_order = bad;
      expect_valid(c, solve(c, 0, 59, mode, warm), 0, 59, mode);
    }
  }
}

// The automatic budget is 4 kicks per node with a floor the caller may lower (the planner uses 50);
// a warm start spends a quarter of it.
TEST(TourSolver, AutomaticBudgetIsFourKicksPerNodeAboveTheFloor) {
  EXPECT_EQ(SolverOptions{}.min_automatic_iterations, 200);  // fcplan tsp's budget
  for (const int n : {20, 80}) {
    const CostMatrix c = random_costs(n, true, 5);
    for (const int floor : {200, 50}) {
      SolverOptions o;
      o.min_automatic_iterations = floor;
      const TourResult r = solve_tour(c, 0, o);
      EXPECT_EQ(r.iterations, std::max(floor, 4 * n)) << n << " nodes, floor " << floor;
      o.initial_order = r.order;
      EXPECT_EQ(solve_tour(c, 0, o).iterations, (std::max(floor, 4 * n) + 3) / 4) << n << " nodes, floor " << floor;
    }
  }
}

TEST(TourSolver, BadInputsAreNamed) {
  EXPECT_THROW(solve_tour(CostMatrix()), PlanningError);
  EXPECT_THROW(solve_tour(CostMatrix(4), 4), PlanningError);
  EXPECT_THROW(solve_path(CostMatrix(4), 1, 1), PlanningError);
  EXPECT_THROW(solve_path(CostMatrix(4), 1, 7), PlanningError);
  CostMatrix c(5, 1.0);
  c(2, 3) = std::numeric_limits<double>::quiet_NaN();
  try {
    solve_tour(c);
    FAIL() << "a NaN cost must be refused";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("cost(2, 3)"), std::string::npos) << e.what();
  }
}

TEST(TourSolver, OneAndTwoNodes) {
  const TourResult one = solve_path(CostMatrix(1), 0, -1);
  EXPECT_EQ(one.order, std::vector<int>{0});
  EXPECT_EQ(one.cost, 0.0);
  CostMatrix two(2);
  two(0, 1) = 3.0;
  two(1, 0) = 5.0;
  EXPECT_EQ(solve_tour(two, 1).order, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(solve_tour(two, 1).cost, 8.0);
  EXPECT_EQ(solve_path(two, 1, 0).order, (std::vector<int>{1, 0}));
}

}  // namespace
}  // namespace fcplan::tsp
