#include "fcplan/viewpoints/lazy_cover.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>

namespace fcplan {

LazyCover::LazyCover(const VisibilityModel& visibility, double tolerance, int batch, bool stop_early)
    : visibility_(visibility), units_(visibility.units()), live_(visibility.units()),
      tolerance_(std::clamp(tolerance, 0.0, 0.5)), batch_(std::max(1, batch)), stop_early_(stop_early) {
  first_word_.push_back(0);
}

std::uint64_t LazyCover::gain(int i) const { return live_.points(words_begin(i), words_end(i), false); }

std::uint64_t LazyCover::bound(int i) const { return live_.points(words_begin(i), words_end(i), true); }

void LazyCover::push(int i, std::uint64_t value) {
  stamp_[i] = picks_.size();
  key_[i] = value;
  if (value > 0) heap_.push({value, i});
}

void LazyCover::add(const std::vector<Pose>& poses, const std::vector<int>& subspaces, const UnitFilter& keep) {
  const std::size_t first = pool_.size();
  for (std::size_t k = 0; k < poses.size(); ++k) pool_.push_back({poses[k], subspaces[k], {}});
  state_.resize(pool_.size(), kBounded);
  order_.resize(pool_.size());
  next_.resize(pool_.size(), 0);
  stamp_.resize(pool_.size(), 0);
  key_.resize(pool_.size(), 0);
  seen_points_.resize(pool_.size(), 0);
  picked_.resize(pool_.size(), 0);
  // Each pose's words in a slot of its own, joined in pose order: the same words for any thread count.
  std::vector<std::vector<ViewWord>> found(poses.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 16), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      visibility_.in_view_words(poses[k], live_, found[k]);
      if (!keep) continue;
      for (ViewWord& v : found[k])
        for_each_unit(v.word, v.todo, [&](std::uint32_t u) {
          if (!keep(k, u)) v.todo &= ~(std::uint64_t{1} << (u & 63));
        });
      std::erase_if(found[k], [](const ViewWord& v) { return v.todo == 0; });
    }
  });
  std::size_t total = words_.size();
  for (const auto& f : found) total += f.size();
  words_.reserve(total);
  for (const auto& f : found) {
    words_.insert(words_.end(), f.begin(), f.end());
    first_word_.push_back(words_.size());
  }
  for (std::size_t k = 0; k < poses.size(); ++k) push(static_cast<int>(first + k), bound(static_cast<int>(first + k)));
}

void LazyCover::pick(int i) {
  picked_[i] = 1;
  evaluations_at_pick_ = evaluations_;
  UnitSet credit;  // its units still uncovered, ascending
  UnitSet& seen = pool_[i].seen;
  for (const ViewWord* v = words_begin(i); v != words_end(i); ++v) {
    for_each_unit(v->word, v->seen, [&](std::uint32_t u) { seen.push_back(u); });
    for_each_unit(v->word, v->seen & live_.live(v->word), [&](std::uint32_t u) { credit.push_back(u); });
  }
  std::uint64_t added = 0;
  for (std::uint32_t u : credit) {
    added += units_.weight(u);
    live_.remove(u);
  }
  covered_points_ += added;
  picks_.push_back(i);
  gains_.push_back(added);
  credited_.push_back(std::move(credit));
}

namespace {

// Walks per group of an evaluation that may stop early: 8 since the walks go to the highest bound
// (16 had been the fastest of 16 / 32 / 48 / 64 before, session 8); 4 walk 2-5 % fewer lines of
// sight but re-roll the presets' picks below their quality floor (docs/benchmark.md, session 11).
constexpr std::size_t kWalkGroup = 8;

// Farthest first, in 16 bands of squared distance: far units are the likeliest to be hidden (more
// of the structure lies between), and each hidden one lowers the bound, so a loser is found out
// sooner. A counting sort of the walks (word index << 6 | bit); within a band they keep their
// (ascending) order.
void order_walks(const VisibilityModel& visibility, const Vec3& eye, const ViewWord* words,
                 std::vector<std::uint32_t>& walks) {
  constexpr int kBands = 16;
  const double range = visibility.camera().max_range();
  const double scale = kBands / (range * range);
  thread_local std::vector<std::uint8_t> band;
  thread_local std::vector<std::uint32_t> out;
  band.resize(walks.size());
  out.resize(walks.size());
  int start[kBands + 1] = {};
  for (std::size_t k = 0; k < walks.size(); ++k) {
    const std::uint32_t u = words[walks[k] >> 6].word * 64 + (walks[k] & 63);
    const double d2 = (visibility.rep_point(u) - eye).squaredNorm();
    band[k] = static_cast<std::uint8_t>(kBands - 1 - std::min(kBands - 1, static_cast<int>(d2 * scale)));
    ++start[band[k] + 1];
  }
  for (int b = 0; b < kBands; ++b) start[b + 1] += start[b];
  for (std::size_t k = 0; k < walks.size(); ++k) out[start[band[k]]++] = walks[k];
  walks.assign(out.begin(), out.end());
}

}  // namespace

std::uint64_t LazyCover::evaluate(int i, std::uint64_t threshold, long long& walks) {
  const Candidate& c = pool_[i];
  ViewWord* const words = words_begin(i);
  std::vector<std::uint32_t>& order = order_[i];
  std::uint32_t& next = next_[i];
  if (state_[i] == kBounded) {
    // The walk order, fixed at the first evaluation: a resumed one goes on where it stopped,
    // passing over the units covered since.
    const auto word_count = static_cast<std::uint32_t>(words_end(i) - words);
    for (std::uint32_t k = 0; k < word_count; ++k) {
      std::uint64_t bits = words[k].todo & live_.live(words[k].word);
      for (; bits != 0; bits &= bits - 1) order.push_back(k << 6 | static_cast<std::uint32_t>(__builtin_ctzll(bits)));
    }
    order_walks(visibility_, c.pose.position, words, order);
    next = 0;
  }
  // What it has seen and has still to walk, in points of uncovered units: counted again only when
  // some pick has covered units since its key was computed.
  std::uint64_t seen = 0, rest = 0;
  if (stamp_[i] == picks_.size()) {
    seen = seen_points_[i];
    rest = key_[i] - seen;
  } else {
    live_.points(words_begin(i), words_end(i), seen, rest);
  }
  // Groups of walks, the bound tested after each; with no best known yet nothing can stop it, and
  // all the walks go in one call (which splits long lists between the cores). A group's scratch is
  // on the stack (a thread waiting for those cores may run another evaluation meanwhile).
  const std::size_t group = threshold > 0 && stop_early_ ? kWalkGroup : order.size() - next;
  std::uint32_t ids_small[kWalkGroup], slot_small[kWalkGroup];
  char clear_small[kWalkGroup];
  std::vector<std::uint32_t> ids_large, slot_large;
  std::vector<char> clear_large;
  if (group > kWalkGroup) {
    ids_large.resize(group);
    slot_large.resize(group);
    clear_large.resize(group);
  }
  std::uint32_t* const ids = group > kWalkGroup ? ids_large.data() : ids_small;
  std::uint32_t* const slot = group > kWalkGroup ? slot_large.data() : slot_small;
  char* const clear = group > kWalkGroup ? clear_large.data() : clear_small;
  while (next < order.size()) {
    std::size_t n = 0;
    for (; next < order.size() && n < group; ++next) {
      const std::uint32_t w = order[next], u = words[w >> 6].word * 64 + (w & 63);
      if (live_.removed()[u]) continue;
      ids[n] = u;
      slot[n++] = w;
    }
    visibility_.lines_of_sight(c.pose.position, ids, n, clear);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint64_t bit = std::uint64_t{1} << (slot[k] & 63);
      ViewWord& v = words[slot[k] >> 6];
      v.todo &= ~bit;
      rest -= units_.weight(ids[k]);
      if (clear[k]) {
        v.seen |= bit;
        seen += units_.weight(ids[k]);
      }
    }
    walks += static_cast<long long>(n);
    // Past the covered units that follow: none left means the gain is exact.
    while (next < order.size() && live_.removed()[words[order[next] >> 6].word * 64 + (order[next] & 63)]) ++next;
    if (seen + rest < threshold) break;
  }
  seen_points_[i] = seen;
  if (next < order.size()) {
    state_[i] = kPartial;
  } else {
    state_[i] = kExact;
    std::vector<std::uint32_t>().swap(order);
  }
  return seen + rest;
}

void LazyCover::run(std::uint64_t min_gain, std::uint64_t stop_points) {
  std::vector<int> fresh;
  std::vector<std::uint64_t> value;
  std::vector<long long> walked;
  int best = -1;  // the best candidate with a fresh exact gain known since the last pick
  std::uint64_t best_gain = 0;
  auto consider = [&](int i, std::uint64_t g) {
    if (best < 0 || g > best_gain || (g == best_gain && i < best)) {
      best = i;
      best_gain = g;
    }
  };
  // One task per entry (simple partitioner): entries cost from a microsecond (a refresh) to a
  // tenth of a millisecond (an evaluation), and chunks of them leave a core idle.
  const auto each = [](std::size_t n, const auto& work) {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k != r.end(); ++k) work(k);
        },
        tbb::simple_partitioner());
  };
  while (!heap_.empty() && covered_points_ < stop_points) {
    const Key top = heap_.top();
    if (picked_[top.index]) {
      heap_.pop();
      continue;
    }
    const bool top_fresh = stamp_[top.index] == picks_.size();
    if (top_fresh && state_[top.index] == kExact) consider(top.index, top.value);
    // No key (an upper bound) beats the best known gain by more than the tolerance, or the cap
    // on evaluations per pick is reached: take it.
    const bool within_tolerance =
        best >= 0 && static_cast<double>(best_gain) >= (1.0 - tolerance_) * static_cast<double>(top.value);
    // The cap takes only a pick worth taking: below min_gain it is as if not reached, and the
    // search goes on (only a within-tolerance best below min_gain ends the cover).
    const bool capped = best >= 0 && !within_tolerance && max_evaluations_ > 0 &&
                        evaluations_ - evaluations_at_pick_ >= max_evaluations_ && best_gain >= min_gain;
    if (within_tolerance || capped) {
      if (best_gain < min_gain) break;
      capped_picks_ += capped;
      pick(best);
      best = -1;
      continue;
    }
    // From the top: stale keys are refreshed on the way (a few popcounts each) and go back into
    // the heap; the first candidates found whose fresh key is a bound, up to a batch, are
    // evaluated together. An exact fresh key at the top is a contender: its turn comes above.
    fresh.clear();
    bool contender = false;
    while (!heap_.empty() && static_cast<int>(fresh.size()) < batch_) {
      const Key t = heap_.top();
      const int i = t.index;
      if (picked_[i]) {
        heap_.pop();
        continue;
      }
      if (t.value < min_gain) break;
      heap_.pop();
      if (stamp_[i] == picks_.size()) {
        if (state_[i] == kExact) {
          heap_.push(t);
          contender = true;
          break;
        }
        fresh.push_back(i);
        continue;
      }
      std::uint64_t seen = 0, rest = 0;
      live_.points(words_begin(i), words_end(i), seen, rest);
      const std::uint64_t v = seen + rest;
      if (state_[i] != kExact) ++refreshes_;
      push(i, v);
      seen_points_[i] = seen;
      if (state_[i] == kExact && v > 0) consider(i, v);
    }
    if (fresh.empty()) {
      if (contender) continue;
      break;  // the top is under min_gain
    }
    // Each evaluation walks until it is exact or its bound falls below the best exact gain known
    // and below every key left in the heap: then another candidate's turn has come. In the round
    // that reaches the cap on evaluations, only below the best gain known: the cap needs an exact
    // gain to take.
    std::uint64_t threshold = best >= 0 ? best_gain : 0;
    int first_evaluations = 0;
    for (const int i : fresh) first_evaluations += state_[i] == kBounded;
    const bool cap_reached =
        max_evaluations_ > 0 && evaluations_ - evaluations_at_pick_ + first_evaluations >= max_evaluations_;
    while (!heap_.empty() && picked_[heap_.top().index]) heap_.pop();
    if (!heap_.empty() && !cap_reached) threshold = std::max(threshold, heap_.top().value);
    value.assign(fresh.size(), 0);
    walked.assign(fresh.size(), 0);
    for (int i : fresh) evaluations_ += state_[i] == kBounded;
    each(fresh.size(), [&](std::size_t k) {
      const int i = fresh[k];
      value[k] = evaluate(i, threshold, walked[k]);
    });
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const int i = fresh[k];
      walks_ += walked[k];
      if (state_[i] == kPartial) ++early_stops_;
      push(i, value[k]);
      if (state_[i] == kExact && value[k] > 0) consider(i, value[k]);
    }
  }
}

void LazyCover::prune() {
  // A unit in a pick's set was uncovered when the pick was evaluated and is seen by it, so the
  // sets prove coverage; counting them is conservative (a pick may see more than its set holds).
  std::vector<int> times(units_.size(), 0);
  for (int i : picks_)
    for (std::uint32_t u : pool_[i].seen) ++times[u];
  std::vector<int> kept_picks;
  std::vector<UnitSet> kept_credit;
  std::vector<char> keep(picks_.size(), 1);
  for (int k = static_cast<int>(picks_.size()) - 1; k >= 0; --k) {
    bool redundant = true;
    for (std::uint32_t u : pool_[picks_[k]].seen)
      if (times[u] < 2) {
        redundant = false;
        break;
      }
    if (!redundant) continue;
    keep[k] = 0;
    for (std::uint32_t u : pool_[picks_[k]].seen) --times[u];
  }
  for (std::size_t k = 0; k < picks_.size(); ++k)
    if (keep[k]) {
      kept_picks.push_back(picks_[k]);
      kept_credit.push_back(std::move(credited_[k]));
    }
  picks_ = std::move(kept_picks);
  credited_ = std::move(kept_credit);
}

}  // namespace fcplan
