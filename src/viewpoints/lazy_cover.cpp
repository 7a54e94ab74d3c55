#include "fcplan/viewpoints/lazy_cover.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <limits>

namespace fcplan {

LazyCover::LazyCover(const VisibilityModel& visibility, double tolerance, int batch, bool stop_early)
    : visibility_(visibility), units_(visibility.units()), live_(visibility), tolerance_(std::clamp(tolerance, 0.0, 0.5)),
      batch_(std::max(1, batch)), stop_early_(stop_early) {
  credit_before_.push_back(0);
}

std::uint64_t LazyCover::gain(int i) const {
  const std::vector<char>& covered = live_.removed();
  std::uint64_t g = 0;
  for (std::uint32_t u : pool_[i].seen)
    if (!covered[u]) g += units_.weight(u);
  return g;
}

std::uint64_t LazyCover::refreshed_bound(int i) const {
  const Candidate& c = pool_[i];
  const CameraFrame f = CameraFrame::of(c.pose.pitch_rad, c.pose.yaw_rad);
  const Aabb box = visibility_.frustum_box(f, c.pose.position);
  auto overlaps = [&](const Aabb& b) {
    return !((b.min.array() > box.max.array()).any() || (b.max.array() < box.min.array()).any());
  };
  // Testing the credits of the picks whose boxes meet the frustum's costs about as much per unit
  // as a recount does per unit in view: recount when they hold more.
  std::size_t to_test = 0;
  for (std::size_t p = stamp_[i]; p < picks_.size(); ++p)
    if (overlaps(credit_box_[p])) to_test += credited_[p].size();
  constexpr std::size_t kRecountAbove = 1000;
  if (to_test > kRecountAbove) return visibility_.frustum_weight(c.pose, live_);
  const FrustumTest test(visibility_.camera(), f, c.pose.position);
  std::uint64_t bound = key_[i];
  for (std::size_t p = stamp_[i]; p < picks_.size(); ++p)
    if (overlaps(credit_box_[p])) bound -= credit_points_.weight_in_view(test, credit_before_[p], credit_before_[p + 1]);
  return bound;
}

void LazyCover::push(int i, std::uint64_t value) {
  stamp_[i] = picks_.size();
  key_[i] = value;
  if (value > 0) heap_.push({value, i});
}

void LazyCover::add(const std::vector<Pose>& poses, const std::vector<int>& subspaces) {
  const std::size_t first = pool_.size();
  for (std::size_t k = 0; k < poses.size(); ++k) pool_.push_back({poses[k], subspaces[k], {}});
  state_.resize(pool_.size(), kBounded);
  pending_.resize(pool_.size());
  stamp_.resize(pool_.size(), 0);
  key_.resize(pool_.size(), 0);
  picked_.resize(pool_.size(), 0);
  std::vector<std::uint64_t> bound(poses.size());
  tbb::parallel_for(std::size_t{0}, poses.size(),
                    [&](std::size_t k) { bound[k] = visibility_.frustum_weight(poses[k], live_); });
  for (std::size_t k = 0; k < poses.size(); ++k) push(static_cast<int>(first + k), bound[k]);
}

void LazyCover::pick(int i) {
  picked_[i] = 1;
  evaluations_at_pick_ = evaluations_;
  UnitSet credit;  // its units still uncovered (a set: each once)
  for (std::uint32_t u : pool_[i].seen)
    if (!live_.removed()[u]) {
      covered_points_ += units_.weight(u);
      credit.push_back(u);
    }
  picks_.push_back(i);
  gains_.push_back(0);
  Aabb box{Vec3::Constant(std::numeric_limits<double>::infinity()), Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (std::uint32_t u : credit) {
    gains_.back() += units_.weight(u);
    const Vec3& p = visibility_.rep_point(u);
    credit_points_.push_back(p, units_.weight(u));
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  credit_box_.push_back(box);
  live_.remove(credit);
  credit_before_.push_back(credit_before_.back() + credit.size());
  credited_.push_back(std::move(credit));
}

std::uint64_t LazyCover::partial_bound(int i) const {
  std::uint64_t b = gain(i);
  for (std::uint32_t u : pending_[i])
    if (!live_.removed()[u]) b += units_.weight(u);
  return b;
}

namespace {

// Walks per group of an evaluation that may stop early. MBS's viewpoint stage, 3 interleaved runs:
// 16 was the fastest of 16 / 32 / 48 / 64 (the last split between the cores); single runs of 8 and
// 24 gave 450 and 349 ms against ~420 (24 picks other viewpoints: MBS's path 1266.5 m, over its
// target). docs/benchmark.md, session 8.
constexpr std::size_t kWalkGroup = 16;

}  // namespace

// Farthest first, in 16 bands of squared distance: far units are the likeliest to be hidden (more
// of the structure lies between), and each hidden one lowers the bound, so a loser is found out
// sooner. A counting sort; within a band the units keep their order.
void LazyCover::order_walks(const Pose& pose, UnitSet& units) const {
  constexpr int kBands = 16;
  const double range = visibility_.camera().max_range();
  const double scale = kBands / (range * range);
  std::vector<std::uint8_t> band(units.size());
  int start[kBands + 1] = {};
  for (std::size_t k = 0; k < units.size(); ++k) {
    const double d2 = (visibility_.rep_point(units[k]) - pose.position).squaredNorm();
    band[k] = static_cast<std::uint8_t>(kBands - 1 - std::min(kBands - 1, static_cast<int>(d2 * scale)));
    ++start[band[k] + 1];
  }
  for (int b = 0; b < kBands; ++b) start[b + 1] += start[b];
  UnitSet out(units.size());
  for (std::size_t k = 0; k < units.size(); ++k) out[start[band[k]]++] = units[k];
  units.swap(out);
}

std::uint64_t LazyCover::evaluate(int i, std::uint64_t threshold, long long& walks) {
  Candidate& c = pool_[i];
  UnitSet& pending = pending_[i];
  std::uint64_t seen = 0, rest = 0;
  if (state_[i] == kBounded) {
    pending = visibility_.units_in_view(c.pose, live_);
    order_walks(c.pose, pending);
  } else {
    std::erase_if(pending, [&](std::uint32_t u) { return live_.removed()[u] != 0; });
    seen = gain(i);
  }
  for (std::uint32_t u : pending) rest += units_.weight(u);
  // Groups of walks, the bound tested after each; with no best known yet nothing can stop it, and
  // all the walks go in one call (which splits long lists between the cores).
  const std::size_t group = threshold > 0 && stop_early_ ? kWalkGroup : pending.size();
  char group_clear[kWalkGroup];
  std::vector<char> all_clear(group > kWalkGroup ? group : 0);
  char* clear = group > kWalkGroup ? all_clear.data() : group_clear;
  std::size_t done = 0;
  while (done < pending.size()) {
    const std::size_t n = std::min(group, pending.size() - done);
    visibility_.lines_of_sight(c.pose.position, pending.data() + done, n, clear);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t u = pending[done + k];
      rest -= units_.weight(u);
      if (clear[k]) {
        c.seen.push_back(u);
        seen += units_.weight(u);
      }
    }
    done += n;
    walks += static_cast<long long>(n);
    if (seen + rest < threshold) break;
  }
  pending.erase(pending.begin(), pending.begin() + static_cast<long>(done));
  if (pending.empty()) {
    state_[i] = kExact;
    UnitSet().swap(pending);
    std::sort(c.seen.begin(), c.seen.end());
  } else {
    state_[i] = kPartial;
  }
  return seen + rest;
}

void LazyCover::run(std::uint64_t min_gain, std::uint64_t stop_points) {
  std::vector<int> batch, refresh, fresh;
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
    // Take from the top every entry with a stale key or no exact gain yet, up to a batch.
    batch.clear();
    while (!heap_.empty() && static_cast<int>(batch.size()) < batch_) {
      const Key t = heap_.top();
      if (picked_[t.index]) {
        heap_.pop();
        continue;
      }
      if (t.value < min_gain || (stamp_[t.index] == picks_.size() && state_[t.index] == kExact)) break;
      heap_.pop();
      batch.push_back(t.index);
    }
    if (batch.empty()) break;  // the top is under min_gain
    // First the stale keys: exact gains refreshed from their sets, bounds re-bounded. Then the
    // fresh bounds at the top earn an evaluation over the units still uncovered, which may stop
    // as soon as it cannot beat the best exact gain known after the refreshes.
    refresh.clear();
    fresh.clear();
    for (int i : batch) (stamp_[i] == picks_.size() ? fresh : refresh).push_back(i);
    value.assign(refresh.size(), 0);
    each(refresh.size(), [&](std::size_t k) {
      const int i = refresh[k];
      value[k] = state_[i] == kExact ? gain(i) : state_[i] == kPartial ? partial_bound(i) : refreshed_bound(i);
    });
    for (std::size_t k = 0; k < refresh.size(); ++k) {
      const int i = refresh[k];
      if (state_[i] != kExact) ++refreshes_;
      push(i, value[k]);
      if (state_[i] == kExact && value[k] > 0) consider(i, value[k]);
    }
    const std::uint64_t threshold = best >= 0 ? best_gain : 0;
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
