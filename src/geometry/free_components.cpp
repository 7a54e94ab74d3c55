#include "fcplan/geometry/free_components.hpp"

#include <cstring>

#include "fcplan/core/disjoint_sets.hpp"

namespace fcplan {

FreeComponents free_components(const VoxelGrid& blocked, const VoxelGrid* also) {
  const Index3 d = blocked.dims();
  const std::uint8_t* b = blocked.data().data();
  const std::uint8_t* a = also ? also->data().data() : nullptr;
  const auto dy = static_cast<std::size_t>(d.y());
  const std::size_t rows = dy * static_cast<std::size_t>(d.z());
  // Eight voxels at a time: a map is mostly long free runs, and a grown one (issue 21's limits) long
  // blocked ones too, so the runs cost words, not voxels. Word k's byte j is free when it is 0.
  const auto word = [&](std::size_t k) {
    std::uint64_t w, v = 0;
    std::memcpy(&w, b + k, 8);
    if (a) std::memcpy(&v, a + k, 8);
    return w | v;
  };
  const auto is_free = [&](std::size_t k) { return b[k] == 0 && (!a || a[k] == 0); };
  constexpr std::uint64_t kLow = 0x0101010101010101ULL, kHigh = 0x8080808080808080ULL;
  const auto has_free_byte = [&](std::uint64_t w) { return ((w - kLow) & ~w & kHigh) != 0; };
  const int nx = d.x();
  FreeComponents out;
  out.row_first.assign(rows + 1, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    out.row_first[row] = out.runs.size();
    const std::size_t base = out.row_base(row, d);
    int x = 0;
    while (x < nx) {
      while (x + 8 <= nx && !has_free_byte(word(base + x))) x += 8;
      while (x < nx && !is_free(base + x)) ++x;
      if (x == nx) break;
      const int x0 = x;
      while (x + 8 <= nx && word(base + x) == 0) x += 8;
      while (x < nx && is_free(base + x)) ++x;
      out.runs.push_back({x0, x});
    }
  }
  out.row_first[rows] = out.runs.size();
  const auto& runs = out.runs;
  const auto& first = out.row_first;
  DisjointSets sets(static_cast<int>(runs.size()));
  // Joins the runs of `row` with the overlapping runs of `other` (both sorted by x).
  const auto join_rows = [&](std::size_t row, std::size_t other) {
    std::size_t i = first[row], j = first[other];
    while (i < first[row + 1] && j < first[other + 1]) {
      if (runs[i].x0 < runs[j].x1 && runs[j].x0 < runs[i].x1) sets.unite(static_cast<int>(i), static_cast<int>(j));
      if (runs[i].x1 < runs[j].x1) ++i;
      else ++j;
    }
  };
  for (std::size_t row = 0; row < rows; ++row) {
    if (row % dy != 0) join_rows(row, row - 1);  // y - 1
    if (row >= dy) join_rows(row, row - dy);     // z - 1
  }
  // Labels per root: the outer component 0 (a run on a face of the grid), the others in order of
  // their first run, so that the labels do not depend on the union order's details.
  constexpr std::int32_t kUnset = -1;
  std::vector<std::int32_t> root_label(runs.size(), kUnset);
  for (std::size_t row = 0; row < rows; ++row) {
    const std::size_t y = row % dy, z = row / dy;
    const bool face_row = y == 0 || z == 0 || y + 1 == dy || z + 1 == static_cast<std::size_t>(d.z());
    for (std::size_t i = first[row]; i < first[row + 1]; ++i)
      if (face_row || runs[i].x0 == 0 || runs[i].x1 == d.x()) root_label[sets.find(static_cast<int>(i))] = 0;
  }
  out.labels = 1;
  out.label.resize(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::int32_t& l = root_label[sets.find(static_cast<int>(i))];
    if (l == kUnset) l = out.labels++;
    out.label[i] = l;
  }
  return out;
}

}  // namespace fcplan
