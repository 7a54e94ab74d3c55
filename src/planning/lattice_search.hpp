// Internal: A* on a voxel lattice (used by SafeSpace).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "fcplan/core/large_buffer.hpp"
#include "fcplan/geometry/voxel_grid.hpp"

namespace fcplan::detail {

// Memory that lattice_astar reuses from one search to the next: per cell of the search box its
// cost, a word holding the search's stamp and the move that reached it, and its blocked flag. A
// cell counts as unreached unless its stamp is the current search's, and a row's flags are copied
// from the grid when the search first reads them, so a search touches only the cells it reaches
// and their neighbours instead of filling its whole box (on MBS the fills and copies were ~45 %
// of A*'s time: boxes of ~180,000 cells for searches of ~1,400). Not for two searches at once:
// one per thread.
struct AstarScratch {
  LargeVector<float> cost;
  LargeVector<std::uint32_t> word;       // stamp << 8 | move (bit 7: closed)
  LargeVector<std::uint8_t> occ;         // the box's blocked flags, row by row as the search reads them
  LargeVector<std::uint32_t> row_stamp;  // per row of the box: the stamp of the search that copied it
  std::uint32_t stamp = 0;               // the last search's, below 2^24
};

// The cells of a shortest 26-connected path from s to g that stays inside the box [lo, hi] and off
// the cells that `blocked` or `also_blocked` (on the same lattice; may be null) mark (cells outside
// the grid are free; s and g are entered even when blocked). A diagonal move needs every cell of
// the box it spans free, so the segment between two consecutive centres crosses free cells only.
// Empty when there is no such path. The search runs from the end that is more closed in (below);
// `from_goal`, when given, tells whether it ran from g. With `pop_limit` > 0 it gives up after
// that many cells, returns empty and sets `*over_limit` (given then). `scratch`: memory to reuse
// (one search at a time), or null for memory of its own. `floor`: the layers (z) below it are
// blocked too, but for s and g.
std::vector<Index3> lattice_astar(const VoxelGrid& blocked, const VoxelGrid* also_blocked, const Index3& lo,
                                  const Index3& hi, const Index3& s, const Index3& g, bool* from_goal = nullptr,
                                  long pop_limit = 0, bool* over_limit = nullptr, AstarScratch* scratch = nullptr,
                                  int floor = std::numeric_limits<int>::min());

// How many of the 26 lattice directions from c meet a cell that `blocked` or `also_blocked` marks
// within 8 cells (outside the grid is free, and c may lie outside it): how closed in c is.
int lattice_enclosure(const VoxelGrid& blocked, const VoxelGrid* also_blocked, const Index3& c);

}  // namespace fcplan::detail
