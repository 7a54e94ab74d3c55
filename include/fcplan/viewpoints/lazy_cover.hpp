// Greedy weighted set cover over candidate poses whose visible sets are computed only when the
// greedy needs them (lazy greedy). Each candidate carries a key: until evaluated, an upper bound of
// what it adds (the uncovered points in its frustum and range, occlusion not tested); once
// evaluated, its exact gain. Keys only fall as coverage grows, so a candidate whose key is fresh
// and tops every other key is the true best (with a tolerance: within that share of the best).
// Exact evaluations test only the units still uncovered, which is all any later gain can use.
//
// Each candidate keeps its units in view as a sparse bitset over unit ids (unit_bits.hpp), found
// once when it joins the pool: the units whose line of sight is still to walk and those walked and
// seen. Every key, bound or gain, is then the points of the uncovered units among them, a few
// popcounts per word, so bringing a key up to date costs about as much as reading it.
//
// An evaluation walks the lines of sight in groups of 8, farthest units first (far units are the
// likeliest to be hidden), and stops as soon as another candidate's turn has come: what it has seen
// plus all it has still to walk is below every key left in the heap and below the best exact gain
// known. It keeps that sum as its key (an upper bound, so the greedy's choices stay exact) and the
// walks still to do, which it resumes only when it is back at the top. The walks thus always go
// to the candidate with the highest bound, and none goes to one whose bound can already be shown
// below another's.
//
// Work is done in rounds from the top of the heap: the stale keys met on the way are refreshed in
// turn (each costs well under a microsecond), and the first `batch` candidates whose fresh key is
// a bound are evaluated together, in parallel (oneTBB). Rounds and early stops depend only on the
// heap, so results never depend on the thread count.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

#include "fcplan/core/large_buffer.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/viewpoints/unit_bits.hpp"

namespace fcplan {

class LazyCover {
 public:
  // `tolerance`: a candidate is taken once no other's key exceeds its exact gain by more than this
  // share (0: the exact greedy choice; a few percent spare most bound refreshes).
  // `batch`: candidates evaluated in one round, on all cores (16 against 4: Pipe 3 % and MBS 0.5 %
  // more walks, and picks nearer the exact greedy's: docs/benchmark.md, session 11).
  // `stop_early` false: every evaluation walks all its units (what early stops spare, for tests).
  explicit LazyCover(const VisibilityModel& visibility, double tolerance = 0.0, int batch = 16,
                     bool stop_early = true);

  // A cap on the search for each pick: once `n` candidates have been evaluated since the last
  // pick, the best exact gain known is taken even if some key still exceeds it by more than the
  // tolerance (0: no cap, the default). The round of evaluations that reaches the cap walks them
  // to an exact gain (or below the best known), so a pick follows up to n + batch - 1 evaluations,
  // and a batch more when that round found nothing to add. It depends only on the heap, never on
  // the thread count.
  void set_max_evaluations_per_pick(int n) { max_evaluations_ = std::max(0, n); }

  // Adds candidates (pose, subspace), their keys bounded against what is covered now. With
  // `keep`, candidate k sees only the units u in its view for which keep(k, u) holds.
  using UnitFilter = std::function<bool(std::size_t k, std::uint32_t u)>;
  void add(const std::vector<Pose>& poses, const std::vector<int>& subspaces, const UnitFilter& keep = {});
  // Picks greedily while the best candidate adds at least `min_gain` points, until `stop_points`
  // points are covered.
  void run(std::uint64_t min_gain, std::uint64_t stop_points = ~std::uint64_t{0});
  // Drops, from the last pick back, picks whose credited units other picks also see. Ends the
  // cover: add() and run() are not to be called after it.
  void prune();

  std::size_t size() const { return pool_.size(); }
  const Candidate& candidate(int i) const { return pool_[i]; }
  const std::vector<int>& picks() const { return picks_; }
  // Per pick: the units it covered first (the greedy's credit).
  const std::vector<UnitSet>& credited() const { return credited_; }
  const std::vector<char>& covered() const { return live_.removed(); }
  // The units not yet covered, with their weights.
  const LiveUnitBits& live() const { return live_; }
  // Per pick made (before any pruning), the points it added: the greedy's coverage curve.
  const std::vector<std::uint64_t>& gains() const { return gains_; }
  std::uint64_t covered_points() const { return covered_points_; }
  int evaluations() const { return evaluations_; }
  int bound_refreshes() const { return refreshes_; }
  // Early stops of evaluations (a candidate resumed and stopped again counts twice), and the
  // lines of sight walked in all.
  int early_stops() const { return early_stops_; }
  // Picks taken by the cap of set_max_evaluations_per_pick.
  int capped_picks() const { return capped_picks_; }
  long long walks() const { return walks_; }

 private:
  struct Key {
    std::uint64_t value;
    int index;
    bool operator<(const Key& o) const { return value != o.value ? value < o.value : index > o.index; }
  };
  // How far a candidate's visible set is known: not at all (its key bounds the frustum), in part
  // (its words' `seen` hold what the walks so far found, `todo` the units still to walk), or wholly.
  enum State : char { kBounded = 0, kPartial = 1, kExact = 2 };
  // The points of the uncovered units candidate i has seen, and with those it has still to walk:
  // its exact gain once evaluated, its key (an upper bound) until then.
  std::uint64_t gain(int i) const;
  std::uint64_t bound(int i) const;
  // Walks candidate i's lines of sight (resuming where it stopped) until it is complete or its
  // bound falls below `threshold`; returns its exact gain or that bound.
  std::uint64_t evaluate(int i, std::uint64_t threshold, long long& walks);
  void push(int i, std::uint64_t value);
  void pick(int i);
  ViewWord* words_begin(int i) { return words_.data() + first_word_[i]; }
  ViewWord* words_end(int i) { return words_.data() + first_word_[i + 1]; }
  const ViewWord* words_begin(int i) const { return words_.data() + first_word_[i]; }
  const ViewWord* words_end(int i) const { return words_.data() + first_word_[i + 1]; }

  const VisibilityModel& visibility_;
  const SurfaceUnits& units_;
  LiveUnitBits live_;  // the units not yet covered
  double tolerance_;
  int batch_;
  std::vector<Candidate> pool_;     // `seen` filled for picks only
  std::vector<State> state_;
  std::vector<std::size_t> first_word_;  // per candidate + 1: its words in words_
  // Per candidate in part evaluated: its walks in order (word index << 6 | bit) and the next one.
  std::vector<std::vector<std::uint32_t>> order_;
  std::vector<std::uint32_t> next_;
  LargeVector<ViewWord> words_;
  std::vector<char> picked_;
  std::vector<std::size_t> stamp_;  // picks made when the key was computed
  std::vector<std::uint64_t> key_;  // the key pushed last
  std::vector<std::uint64_t> seen_points_;  // of the key pushed last after an evaluation: what it had seen
  std::priority_queue<Key> heap_;
  std::vector<int> picks_;
  std::vector<UnitSet> credited_;
  std::vector<std::uint64_t> gains_;
  std::uint64_t covered_points_ = 0;
  bool stop_early_;
  int max_evaluations_ = 0;
  int evaluations_ = 0, refreshes_ = 0, early_stops_ = 0, capped_picks_ = 0;
  int evaluations_at_pick_ = 0;  // evaluations_ when the last pick was made
  long long walks_ = 0;
};

}  // namespace fcplan
