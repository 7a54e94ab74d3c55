// Internal: the pieces of the heuristic solver on a SymmetricProblem, and the exact search.
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/planning/tsp/tsp.hpp"
#include "problem.hpp"

namespace fcplan::tsp::detail {

// Greedy edge: the cheapest candidate edges first (fixed edges before all), no node of degree three,
// no early cycle; the fragments are then joined nearest end first. A closed tour of every node.
std::vector<int> greedy_edge_tour(const SymmetricProblem& p, const std::vector<std::vector<int>>& neighbours);

struct IteratedResult {
  std::vector<int> order;
  int iterations = 0;
};

// Whether `order` lists each of 0 .. n-1 exactly once.
bool is_tour_of(const std::vector<int>& order, int n);

// Construction (or options.initial_order when it is a tour of the problem's nodes), 2-opt + Or-opt,
// the LK style descent, then options.iterations (>= 0) double-bridge kicks, each kept only when the
// tour after the descent is no longer than before.
IteratedResult iterated_search(const SymmetricProblem& p, const SolverOptions& options);

// Held-Karp dynamic programming on the original (possibly asymmetric) costs, O(2^n n^2).
// closed: the tour from start; otherwise the path from start to end (-1: free end).
std::vector<int> held_karp(const CostMatrix& cost, int start, int end, bool closed);

}  // namespace fcplan::tsp::detail
