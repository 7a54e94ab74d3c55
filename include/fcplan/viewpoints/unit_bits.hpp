// Sets of surface units as bitsets over unit ids: word w holds units 64 w .. 64 w + 63. Units are
// numbered cell by cell (surface_units.hpp), so the units in one camera's view fill few words
// (on average 16 words for Pipe's ~300 units in view, 22 for MBS's ~600), and a set is kept as its
// non-empty words only. Counting the points of a set's units not yet covered is then a few
// popcounts per word (LiveUnitBits), where a recount of the frustum tested every unit in view.
#pragma once

#include <cstdint>
#include <vector>

#include "fcplan/viewpoints/surface_units.hpp"

namespace fcplan {

// One non-empty word of a candidate pose's sets: the units in its view whose line of sight is
// still to walk (`todo`), and those walked and found clear (`seen`).
struct ViewWord {
  std::uint64_t todo = 0;
  std::uint64_t seen = 0;
  std::uint32_t word = 0;
};

// The units not yet covered, with their weights (cloud points) in bit planes: plane b of word w
// holds bit b of the weight of each live unit of the word, so the points of the live units among
// a mask are sum_b popcount(mask & plane_b) << b. Weights are small (Pipe at most 2, MBS 6,
// Christ 23 points per unit): 2 to 5 planes.
class LiveUnitBits {
 public:
  explicit LiveUnitBits(const SurfaceUnits& units);

  std::size_t word_count() const { return live_.size(); }
  int planes() const { return planes_; }
  // The live units of word w.
  std::uint64_t live(std::uint32_t w) const { return live_[w]; }
  // The weight planes of word w: planes() words.
  const std::uint64_t* planes_of(std::uint32_t w) const { return plane_.data() + static_cast<std::size_t>(w) * planes_; }
  // Per unit: covered (removed).
  const std::vector<char>& removed() const { return removed_; }
  // The points of the live units in the words' `seen` sets, and with `todo` too: a candidate's
  // exact gain once it is evaluated, and its upper bound until then.
  std::uint64_t points(const ViewWord* first, const ViewWord* last, bool with_todo) const;
  // Both in one pass: the points of the live units in `seen`, and those in `todo`.
  void points(const ViewWord* first, const ViewWord* last, std::uint64_t& seen, std::uint64_t& todo) const;
  // Marks unit u covered (u live).
  void remove(std::uint32_t u);

 private:
  int planes_ = 1;
  std::vector<std::uint64_t> live_;
  std::vector<std::uint64_t> plane_;  // per word, planes_ words
  std::vector<char> removed_;
};

// Calls visit(u) for every unit u set in `bits`, the bits of word w, in ascending order.
template <class Visit>
void for_each_unit(std::uint32_t w, std::uint64_t bits, Visit&& visit) {
  while (bits != 0) {
    visit(static_cast<std::uint32_t>(w * 64u + static_cast<unsigned>(__builtin_ctzll(bits))));
    bits &= bits - 1;
  }
}

}  // namespace fcplan
