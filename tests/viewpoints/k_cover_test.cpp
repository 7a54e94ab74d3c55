// The greedy K-cover (viewpoints/k_cover.hpp) against brute force: the exact minimum K-cover over
// every subset of at most 12 candidates, and the triangulation-angle rule on constructed pairs.
#include "fcplan/viewpoints/k_cover.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fcplan/core/angles.hpp"

namespace fcplan {
namespace {

// An eye at `distance` from the origin, `angle_deg` about z from +x.
Vec3 eye_at(double angle_deg, double distance = 5.0) {
  const double a = deg2rad(angle_deg);
  return distance * Vec3(std::cos(a), std::sin(a), 0.0);
}

bool covers(const KCoverProblem& p, const std::vector<KCoverCandidate>& c, const std::vector<int>& chosen,
            const std::vector<char>& coverable) {
  const std::vector<TargetViews> v = views_after(p, c, chosen);
  for (std::size_t t = 0; t < p.targets.size(); ++t)
    if (coverable[t] && v[t].deficit(p.rule) != 0) return false;
  return true;
}

// The fewest candidates that cover every target all of them together cover (2^n subsets).
int brute_force_minimum(const KCoverProblem& p, const std::vector<KCoverCandidate>& c, std::vector<char>& coverable) {
  const int n = static_cast<int>(c.size());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  const std::vector<TargetViews> full = views_after(p, c, all);
  coverable.assign(p.targets.size(), 0);
  for (std::size_t t = 0; t < p.targets.size(); ++t) coverable[t] = full[t].deficit(p.rule) == 0;
  int best = n;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    const int size = __builtin_popcount(mask);
    if (size >= best) continue;
    std::vector<int> chosen;
    for (int i = 0; i < n; ++i)
      if (mask >> i & 1u) chosen.push_back(i);
    if (covers(p, c, chosen, coverable)) best = size;
  }
  return best;
}

TEST(KCover, TheAngleRuleHoldsOnConstructedPairs) {
  const MultiViewRule rule{2, 10.0};
  // Two views 9 degrees apart: counted twice, but not triangulated.
  TargetViews v;
  v.add(eye_at(0).normalized(), rule);
  EXPECT_EQ(v.deficit(rule), 2);
  EXPECT_EQ(v.deficit_with(eye_at(9).normalized(), rule), 1);
  v.add(eye_at(9).normalized(), rule);
  EXPECT_EQ(v.count, 2);
  EXPECT_FALSE(v.angle_met);
  EXPECT_EQ(v.deficit(rule), 1);
  // A third view 11 degrees from the first (2 from the second) completes it.
  EXPECT_EQ(v.deficit_with(eye_at(11).normalized(), rule), 0);
  v.add(eye_at(11).normalized(), rule);
  EXPECT_TRUE(v.angle_met);
  EXPECT_EQ(v.deficit(rule), 0);
  // Angle 0 turns the rule off: two views from one direction cover.
  const MultiViewRule off{2, 0.0};
  TargetViews w;
  w.add(Vec3::UnitX(), off);
  w.add(Vec3::UnitX(), off);
  EXPECT_EQ(w.deficit(off), 0);
}

TEST(KCover, AConstructedInstanceGetsTheMinimum) {
  // Four targets on a line, K = 2 with the angle rule: candidates 0 and 1 each see all four from
  // directions 90 degrees apart; the others see pairs from one side. The minimum is {0, 1}.
  KCoverProblem p;
  p.rule = {2, 10.0};
  for (int t = 0; t < 4; ++t) p.targets.push_back(Vec3(t, 0, 0));
  std::vector<KCoverCandidate> c;
  c.push_back({Vec3(1.5, -20, 0), {0, 1, 2, 3}});
  c.push_back({Vec3(-20, 0, 0.5), {0, 1, 2, 3}});
  c.push_back({Vec3(0.5, 5, 0), {0, 1}});
  c.push_back({Vec3(2.5, 5, 0), {2, 3}});
  c.push_back({Vec3(0.5, 5, 3), {0, 1}});
  std::vector<char> coverable;
  EXPECT_EQ(brute_force_minimum(p, c, coverable), 2);
  const std::vector<int> picks = greedy_k_cover(p, c);
  EXPECT_EQ(picks, (std::vector<int>{0, 1}));
}

TEST(KCover, MatchesBruteForceOnRandomInstances) {
  // 12 candidates on a circle around 20 targets, each seeing a random subset; K from 1 to 3, with
  // and without the angle rule, some targets with a prior view. The greedy covers exactly what
  // brute force says can be covered, and needs at most the greedy's logarithmic factor over the
  // exact minimum; it finds the minimum in most instances.
  std::mt19937 rng(25);
  int at_minimum = 0, instances = 0;
  for (int trial = 0; trial < 60; ++trial) {
    KCoverProblem p;
    p.rule = {1 + trial % 3, trial % 2 ? 10.0 : 0.0};
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int t = 0; t < 20; ++t) p.targets.push_back(Vec3(u(rng), u(rng), u(rng)));
    p.weight.assign(20, 1);
    for (int t = 0; t < 20; ++t) p.weight[t] = 1 + rng() % 3;
    p.prior.assign(20, {});
    for (int t = 0; t < 20; t += 4) p.prior[t].add(Vec3::UnitZ(), p.rule);
    std::vector<KCoverCandidate> c(12);
    for (int i = 0; i < 12; ++i) {
      c[i].eye = eye_at(30.0 * i + 7.0 * (trial % 5), 6.0) + Vec3(0, 0, u(rng));
      for (std::uint32_t t = 0; t < 20; ++t)
        if (rng() % 100 < 45) c[i].sees.push_back(t);
    }
    std::vector<char> coverable;
    const int minimum = brute_force_minimum(p, c, coverable);
    const std::vector<int> picks = greedy_k_cover(p, c);
    ASSERT_TRUE(covers(p, c, picks, coverable)) << "trial " << trial;
    // Nothing coverable is left out, and nothing else is covered.
    const std::vector<TargetViews> v = views_after(p, c, picks);
    for (std::size_t t = 0; t < 20; ++t) EXPECT_EQ(v[t].deficit(p.rule) == 0, static_cast<bool>(coverable[t]));
    // The greedy's bound: H(largest total deficit a pick can lower), here at most 20 * 4 * 3 = 240.
    const double harmonic = std::log(240.0) + 1.0;
    EXPECT_LE(static_cast<double>(picks.size()), harmonic * std::max(1, minimum)) << "trial " << trial;
    EXPECT_GE(static_cast<int>(picks.size()), minimum) << "trial " << trial;
    at_minimum += static_cast<int>(picks.size()) == minimum;
    ++instances;
  }
  // Measured: 47 of 60 at the minimum.
  EXPECT_GE(at_minimum, instances * 3 / 4);
}

TEST(KCover, ExclusionsRuleOutNeighbours) {
  // Three candidates see the one target; picking 0 rules out 1 (too close in time): the K = 2
  // cover is {0, 2}.
  KCoverProblem p;
  p.rule = {2, 0.0};
  p.targets = {Vec3::Zero()};
  std::vector<KCoverCandidate> c{{eye_at(0), {0}}, {eye_at(20), {0}}, {eye_at(40), {0}}};
  const std::vector<int> picks = greedy_k_cover(p, c, [](int i, std::vector<char>& out) {
    if (i == 0) out[1] = 1;
  });
  EXPECT_EQ(picks, (std::vector<int>{0, 2}));
}

}  // namespace
}  // namespace fcplan
