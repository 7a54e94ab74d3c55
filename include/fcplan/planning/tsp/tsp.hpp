// The tour solver (paper VI: the global sequence and every local path are travelling-salesman
// problems). A library component of its own: a cost matrix in, an order of its nodes out.
//
// The original called an external program through text files with integer-rounded costs; here
// costs are doubles, symmetric or not, and the solver is:
//   - exact dynamic programming (Held-Karp) for at most `exact_max_nodes` nodes (default 12);
//   - otherwise greedy-edge construction, a 2-opt + Or-opt descent, then an iterated Lin-Kernighan
//     style search (chains of 2-opt moves and sequential 3-opt segment moves, neighbour lists,
//     don't-look bits) restarted by random segment-local double-bridge kicks.
// Asymmetric problems go through the standard 2n-node symmetric transformation; open paths with a
// fixed start (and optionally a fixed end) through a dummy node whose edges are fixed.
// The result depends only on the costs and the options (iteration budget and seed), never on the
// machine, unless a time limit is set.
#pragma once

#include <cstdint>
#include <vector>

namespace fcplan::tsp {

// A dense n x n matrix of travel costs; cost(i, j) is the cost of going from i to j. The diagonal
// is ignored. Every other entry must be finite.
class CostMatrix {
 public:
  CostMatrix() = default;
  explicit CostMatrix(int n, double fill = 0.0);

  int size() const { return n_; }
  double operator()(int i, int j) const { return data_[index(i, j)]; }
  double& operator()(int i, int j) { return data_[index(i, j)]; }
  // Whether cost(i, j) == cost(j, i) for every pair (exactly).
  bool is_symmetric() const;

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * n_ + j; }
  int n_ = 0;
  std::vector<double> data_;
};

struct SolverOptions {
  std::uint64_t seed = 1;
  // Kicks of the iterated search (the budget). Negative = automatic: 4 n, at least
  // `min_automatic_iterations`.
  int iterations = -1;
  int min_automatic_iterations = 200;
  // Wall-clock limit in seconds on top of the iteration budget; 0 = none. A time limit makes the
  // result depend on the machine; the planner never sets one.
  double time_limit_s = 0.0;
  int neighbours = 10;        // candidate neighbours per node (nearest by cost)
  // A tour or path to start from instead of the greedy construction, in the form solve_tour or
  // solve_path returns (every node once, from the start; a path ends at its fixed end). For
  // re-solving a problem whose costs changed a little: the descent repairs it, so a quarter of the
  // kicks (of `iterations`, automatic or not) is spent. Used for symmetric costs only; ignored
  // (construction, the full budget) when it is not such an order.
  std::vector<int> initial_order;
  int exact_max_nodes = 12;   // problems this small are solved exactly (at most 16)
};

struct TourResult {
  // The nodes in visiting order, starting with the start node. Closed tour: every node once, the
  // return to the start is implied. Open path: from the start to the end (the fixed one, if given).
  std::vector<int> order;
  double cost = 0.0;        // the sum of cost(i, j) along `order` (closed: including the return)
  bool exact = false;       // solved by dynamic programming: provably optimal
  int iterations = 0;       // kicks spent by the iterated search
};

// The shortest closed tour through every node, listed from `start`.
// Throws PlanningError for an empty matrix, a start out of range or a non-finite cost.
TourResult solve_tour(const CostMatrix& cost, int start = 0, const SolverOptions& options = {});

// The shortest open path through every node from `start` to `end`; end = -1 leaves it free.
// Throws PlanningError as solve_tour, and when end == start with more than one node.
TourResult solve_path(const CostMatrix& cost, int start, int end = -1, const SolverOptions& options = {});

// The cost of visiting `order` (closed: with the return edge).
double order_cost(const CostMatrix& cost, const std::vector<int>& order, bool closed);

}  // namespace fcplan::tsp
