#include "fcplan/geometry/free_components.hpp"

#include "fcplan/core/disjoint_sets.hpp"

namespace fcplan {

FreeComponents free_components(const VoxelGrid& blocked, const VoxelGrid* also) {
  const Index3 d = blocked.dims();
  const auto& b = blocked.data();
  const std::uint8_t* a = also ? also->data().data() : nullptr;
  const auto is_free = [&](std::size_t k) { return b[k] == 0 && (!a || a[k] == 0); };
  const auto dy = static_cast<std::size_t>(d.y());
  const std::size_t rows = dy * static_cast<std::size_t>(d.z());
  FreeComponents out;
  out.row_first.assign(rows + 1, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    out.row_first[row] = out.runs.size();
    const std::size_t base = out.row_base(row, d);
    int x = 0;
    while (x < d.x()) {
      while (x < d.x() && !is_free(base + x)) ++x;
      if (x == d.x()) break;
      const int x0 = x;
      while (x < d.x() && is_free(base + x)) ++x;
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
