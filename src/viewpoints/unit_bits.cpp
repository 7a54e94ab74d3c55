#include "fcplan/viewpoints/unit_bits.hpp"

#include <algorithm>
#include <bit>


namespace fcplan {

LiveUnitBits::LiveUnitBits(const SurfaceUnits& units) {
  std::uint32_t heaviest = 1;
  for (std::size_t u = 0; u < units.size(); ++u) heaviest = std::max(heaviest, units.weight(u));
  planes_ = std::bit_width(heaviest);
  const std::size_t words = (units.size() + 63) / 64;
  live_.assign(words, 0);
  plane_.assign(words * planes_, 0);
  for (std::size_t u = 0; u < units.size(); ++u) {
    const std::uint64_t bit = std::uint64_t{1} << (u & 63);
    live_[u >> 6] |= bit;
    for (int b = 0; b < planes_; ++b)
      if ((units.weight(u) >> b) & 1u) plane_[(u >> 6) * planes_ + b] |= bit;
  }
  removed_.assign(units.size(), 0);
}

void LiveUnitBits::remove(std::uint32_t u) {
  const std::uint64_t keep = ~(std::uint64_t{1} << (u & 63));
  live_[u >> 6] &= keep;
  for (int b = 0; b < planes_; ++b) plane_[(u >> 6) * planes_ + b] &= keep;
  removed_[u] = 1;
}

namespace {

template <bool kWithTodo>
inline std::uint64_t weighted_count(const std::uint64_t* planes, int plane_count, const ViewWord* first,
                                    const ViewWord* last) {
  std::uint64_t sum = 0;
  for (const ViewWord* v = first; v != last; ++v) {
    const std::uint64_t mask = kWithTodo ? v->seen | v->todo : v->seen;
    const std::uint64_t* p = planes + static_cast<std::size_t>(v->word) * plane_count;
    for (int b = 0; b < plane_count; ++b) sum += static_cast<std::uint64_t>(std::popcount(mask & p[b])) << b;
  }
  return sum;
}

inline void weighted_counts(const std::uint64_t* planes, int plane_count, const ViewWord* first, const ViewWord* last,
                            std::uint64_t& seen, std::uint64_t& todo) {
  seen = todo = 0;
  for (const ViewWord* v = first; v != last; ++v) {
    const std::uint64_t* p = planes + static_cast<std::size_t>(v->word) * plane_count;
    for (int b = 0; b < plane_count; ++b) {
      seen += static_cast<std::uint64_t>(std::popcount(v->seen & p[b])) << b;
      todo += static_cast<std::uint64_t>(std::popcount(v->todo & p[b])) << b;
    }
  }
}

using WeightedCount = std::uint64_t (*)(const std::uint64_t*, int, const ViewWord*, const ViewWord*);
using WeightedCounts = void (*)(const std::uint64_t*, int, const ViewWord*, const ViewWord*, std::uint64_t&,
                                std::uint64_t&);

// The baseline x86-64 has no popcount instruction (std::popcount is then a dozen instructions):
// a copy compiled for it, chosen once at the first call where the CPU has it. Not by the loader
// (target_clones, an ifunc): under ThreadSanitizer the chooser would run before TSan's runtime is up.
#if defined(__x86_64__) && defined(__GNUC__)
template <bool kWithTodo>
__attribute__((target("popcnt"))) std::uint64_t weighted_count_popcnt(const std::uint64_t* planes, int plane_count,
                                                                      const ViewWord* first, const ViewWord* last) {
  return weighted_count<kWithTodo>(planes, plane_count, first, last);
}
template <bool kWithTodo>
WeightedCount choose() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("popcnt") ? weighted_count_popcnt<kWithTodo> : weighted_count<kWithTodo>;
}
__attribute__((target("popcnt"))) void weighted_counts_popcnt(const std::uint64_t* planes, int plane_count,
                                                              const ViewWord* first, const ViewWord* last,
                                                              std::uint64_t& seen, std::uint64_t& todo) {
  weighted_counts(planes, plane_count, first, last, seen, todo);
}
WeightedCounts choose_counts() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("popcnt") ? weighted_counts_popcnt : weighted_counts;
}
#else
template <bool kWithTodo>
WeightedCount choose() {
  return weighted_count<kWithTodo>;
}
WeightedCounts choose_counts() { return weighted_counts; }
#endif

}  // namespace

std::uint64_t LiveUnitBits::points(const ViewWord* first, const ViewWord* last, bool with_todo) const {
  static const WeightedCount with = choose<true>(), without = choose<false>();
  return (with_todo ? with : without)(plane_.data(), planes_, first, last);
}

void LiveUnitBits::points(const ViewWord* first, const ViewWord* last, std::uint64_t& seen, std::uint64_t& todo) const {
  static const WeightedCounts counts = choose_counts();
  counts(plane_.data(), planes_, first, last, seen, todo);
}

}  // namespace fcplan
