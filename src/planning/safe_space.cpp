#include "fcplan/planning/safe_space.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/free_components.hpp"
#include "lattice_search.hpp"

namespace fcplan {

namespace {

VoxelGrid coarse_lattice(const VoxelGrid& fine, const VoxelGrid* also) {
  const Index3& d = fine.dims();
  const Vec3 far = fine.origin() + d.cast<double>() * fine.resolution();
  VoxelGrid coarse(Aabb{fine.origin(), far}, 2.0 * fine.resolution(), 0.0);
  const std::uint8_t* f = fine.data().data();
  const std::uint8_t* a = also ? also->data().data() : nullptr;
  // Row by row into the coarse row below it: the loop has no bounds checks, and it costs a grown
  // map (issue 21's limits, tens of millions of voxels) a pass over memory, not an index per voxel.
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y) {
      const std::size_t row = fine.linear({0, y, z});
      std::uint8_t* c = coarse.data().data() + coarse.linear({0, y / 2, z / 2});
      for (int x = 0; x < d.x(); ++x) c[x / 2] |= static_cast<std::uint8_t>((f[row + x] | (a ? a[row + x] : 0)) != 0);
    }
  return coarse;
}

// Per cell of `grid`: its free component's label (0 the outer one), -1 where blocked.
void label_free_cells(const VoxelGrid& grid, const VoxelGrid* also, LargeVector<std::int32_t>& out) {
  const FreeComponents free = free_components(grid, also);
  out.assign(grid.size(), -1);
  for (std::size_t row = 0; row + 1 < free.row_first.size(); ++row)
    for (std::size_t i = free.row_first[row]; i < free.row_first[row + 1]; ++i) {
      const std::size_t base = free.row_base(row, grid.dims());
      std::fill(out.begin() + static_cast<std::ptrdiff_t>(base + free.runs[i].x0),
                out.begin() + static_cast<std::ptrdiff_t>(base + free.runs[i].x1), free.label[i]);
    }
}

// Whether no lattice path (lattice_astar's moves) joins cells s and g, given the free components'
// labels (label_free_cells). A path leaves a blocked end (the search enters the ends anyway) by a
// face move, or by a diagonal one whose swept cells, the end's face neighbours among them, are
// free: it reaches the components of its free face neighbours only. Outside the grid is the outer
// component, 0.
bool ends_separated(const VoxelGrid& lattice, const LargeVector<std::int32_t>& labels, const Index3& s, const Index3& g) {
  if ((s - g).cwiseAbs().maxCoeff() <= 1) return false;
  const auto label = [&](const Index3& i) { return lattice.inside(i) ? labels[lattice.linear(i)] : 0; };
  const auto reachable = [&](const Index3& c, std::vector<std::int32_t>& out) {
    if (label(c) >= 0) return out.push_back(label(c));
    for (int k = 0; k < 3; ++k)
      for (const int step : {-1, 1}) {
        const std::int32_t l = label(c + step * Index3::Unit(k));
        if (l >= 0 && std::find(out.begin(), out.end(), l) == out.end()) out.push_back(l);
      }
  };
  std::vector<std::int32_t> ls, lg;
  reachable(s, ls);
  reachable(g, lg);
  for (std::int32_t l : ls)
    if (std::find(lg.begin(), lg.end(), l) != lg.end()) return false;
  return true;
}

}  // namespace

struct SafeSpace::SearchMemory {
  tbb::enumerable_thread_specific<detail::AstarScratch> per_thread;
};

SafeSpace::~SafeSpace() = default;

SafeSpace::SafeSpace(const VoxelMap& map, double floor_z)
    : inflated_(map.inflated), floor_z_(floor_z), search_memory_(std::make_unique<SearchMemory>()) {
  struct Coarse {  // builds the coarse lattice however the constructor returns
    SafeSpace& self;
    ~Coarse() {
      if (self.inflated_.size() > 0) self.coarse_ = coarse_lattice(self.inflated_, self.internal_);
    }
  } coarse{*this};
  if (map.internal.size() == 0) return;
  const bool aligned = map.internal.dims() == map.inflated.dims() &&
                       (map.internal.origin() - map.inflated.origin()).norm() < 1e-9 &&
                       map.internal.resolution() == map.inflated.resolution();
  if (aligned) {
    internal_ = &map.internal;
    return;
  }
  resampled_ = map.inflated;
  auto& data = resampled_.data();
  for (std::size_t k = 0; k < data.size(); ++k) data[k] = map.internal.at(resampled_.centre_of(resampled_.unlinear(k)));
  internal_ = &resampled_;
}

bool SafeSpace::segment_free(const Vec3& a, const Vec3& b) const {
  const auto free = [&](const Vec3& p, const Vec3& q) {
    return traverse_segment(inflated_, p, q, [&](const Index3& i) { return !blocked(i); });
  };
  if (!free(a, b)) return false;
  // A segment that grazes a blocked voxel's edge or corner passes the traversal or not depending on
  // rounding (and the trajectory stage, which traverses pieces of it, may see it blocked). Six
  // copies shifted by a sixth of a voxel along each axis must be free too.
  const double d = inflated_.resolution() / 6.0;
  for (int k = 0; k < 3; ++k)
    for (const double sign : {-1.0, 1.0}) {
      const Vec3 shift = sign * d * Vec3::Unit(k);
      if (!free(a + shift, b + shift)) return false;
    }
  return true;
}

Leg SafeSpace::leg(const Vec3& a, const Vec3& b) const {
  if (segment_free(a, b)) {
    Leg leg;
    leg.length_m = (b - a).norm();
    return leg;
  }
  return detour(a, b);
}

Leg SafeSpace::detour(const Vec3& a, const Vec3& b) const {
  Leg leg;
  leg.length_m = (b - a).norm();
  leg.searched = true;
  const std::optional<std::vector<Vec3>> inner = astar(a, b);
  if (!inner) {
    leg.reachable = false;
    return leg;
  }
  // The polyline a, inner points, b, whose every hop is free; then pull the string: from each
  // anchor jump to the farthest point of an unbroken run of visible ones.
  std::vector<Vec3> pts{a};
  pts.insert(pts.end(), inner->begin(), inner->end());
  pts.push_back(b);
  std::size_t i = 0;
  while (i + 1 < pts.size()) {
    std::size_t j = i + 1;
    while (j + 1 < pts.size() && segment_free(pts[i], pts[j + 1])) ++j;
    if (j + 1 < pts.size()) leg.via.push_back(pts[j]);
    i = j;
  }
  leg.length_m = 0.0;
  Vec3 prev = a;
  for (const Vec3& v : leg.via) {
    leg.length_m += (v - prev).norm();
    prev = v;
  }
  leg.length_m += (b - prev).norm();
  return leg;
}

bool SafeSpace::polyline_free(const Vec3& a, const std::vector<Vec3>& centres, const Vec3& b) const {
  Vec3 prev = a;
  for (std::size_t k = 1; k + 1 < centres.size(); ++k) {
    if (!segment_free(prev, centres[k])) return false;
    prev = centres[k];
  }
  return segment_free(prev, b);
}

int SafeSpace::search_floor(const VoxelGrid& lattice, const Vec3& a, const Vec3& b) const {
  if (!std::isfinite(floor_z_)) return std::numeric_limits<int>::min();
  const int layer = lattice.first_layer_at_or_above(floor_z_);
  int floor = layer;
  // An end below the floor (a start lower than the ground) must be left and reached: that search
  // may use the layers down to the end's own. On the map's lattice so may an end just above the
  // floor whose voxel lies in the layer below (its centres are at most half a voxel under the
  // floor): from a voxel in a blocked row only a straight climb is left, and a slab above it would
  // cut it off. The coarse lattice keeps its floor: a search that fails there runs on the map's.
  for (const Vec3& p : {a, b}) {
    const int z = lattice.index_of(p).z();
    if (p.z() < floor_z_ || (&lattice == &inflated_ && z < layer)) floor = std::min(floor, z);
  }
  return floor;
}

std::vector<Index3> SafeSpace::lattice_path(const VoxelGrid& lattice, const VoxelGrid* also, const Index3& s,
                                            const Index3& g, int windows, int floor) const {
  // The whole domain: the grid and both ends with a free rim (outside the grid all is free), cut
  // at the floor (the layers below it are the box's blocked rim, or blocked rows beside an end's
  // own cell when that lies below it).
  Index3 full_lo = s.cwiseMin(g).cwiseMin(Index3::Zero()) - Index3::Constant(2);
  full_lo.z() = std::max(full_lo.z(), std::min({floor, s.z(), g.z()}));
  const Index3 full_hi = s.cwiseMax(g).cwiseMax(lattice.dims() - Index3::Ones()) + Index3::Constant(2);
  // Windows around the two ends, growing, then the whole domain: most detours stay close to the
  // straight line, and a search's cost grows with its box. A search that fails explores all its
  // window can reach, so the first window is generous: twice the ends' distance on each side (on
  // MBS, half of it failed 79 times; this one 0.2x the path search's time less, same paths).
  std::vector<Index3> cells;
  int margin = std::max(8, 2 * (s - g).cwiseAbs().maxCoeff());
  for (int attempt = 0; attempt < windows && cells.empty(); ++attempt, margin *= 4) {
    Index3 lo = (s.cwiseMin(g) - Index3::Constant(margin)).cwiseMax(full_lo);  // full_lo holds the floor
    Index3 hi = (s.cwiseMax(g) + Index3::Constant(margin)).cwiseMin(full_hi);
    if (attempt == 2) lo = full_lo, hi = full_hi;
    // A search that runs long may be exhausting the free space around one end while the other
    // end sits in a pocket of its own: then the lattice's free components (labelled once, a few
    // ms) say so at once, and no window can succeed. Else the search runs again without the
    // limit, so the path is the one it would have found (on one MBS viewpoint set, five failing
    // coarse searches took 187 ms, 96 ms the first).
    bool over = false;
    // A search runs to its end without waiting on other tasks, so it never shares its thread's
    // memory. Boxes above kReusedCells get memory of their own, freed after the search, so that a
    // rare search of the whole domain does not leave every thread holding 9 bytes per cell of it.
    const double box_cells = (hi - lo + Index3::Constant(3)).cast<double>().prod();
    detail::AstarScratch* memory = box_cells <= kReusedCells ? &search_memory_->per_thread.local() : nullptr;
    cells = detail::lattice_astar(lattice, also, lo, hi, s, g, nullptr, kPopsBeforeLabelling, &over, memory, floor);
    if (over) {
      long_searches_.fetch_add(1, std::memory_order_relaxed);
      if (separated_on(lattice, s, g)) return {};
      cells = detail::lattice_astar(lattice, also, lo, hi, s, g, nullptr, 0, nullptr, memory, floor);
    }
    if (lo == full_lo && hi == full_hi) break;
  }
  return cells;
}

bool SafeSpace::separated_on(const VoxelGrid& lattice, const Index3& s, const Index3& g) const {
  if (&lattice == &coarse_) {
    std::call_once(coarse_labelled_, [this] {
      label_free_cells(coarse_, nullptr, coarse_component_);
      have_coarse_components_.store(true, std::memory_order_release);
    });
    return coarse_separated(s, g);
  }
  std::call_once(labelled_, [this] { label_components(); });
  return separated(s, g);
}

std::optional<std::vector<Vec3>> SafeSpace::mend(const Vec3& a, const std::vector<Vec3>& coarse, const Vec3& b) const {
  std::vector<Vec3> hops{a};
  hops.insert(hops.end(), coarse.begin() + 1, coarse.end() - 1);
  hops.push_back(b);
  std::vector<Vec3> inner;
  for (std::size_t k = 0; k + 1 < hops.size(); ++k) {
    if (k > 0) inner.push_back(hops[k]);
    if (segment_free(hops[k], hops[k + 1])) continue;
    const Index3 s = inflated_.index_of(hops[k]), g = inflated_.index_of(hops[k + 1]);
    if (s == g) return std::nullopt;
    // One window only: a hop that cannot be mended close by is left to the search on the map.
    // Every centre of the mending path, its end voxels' too (a hop into or out of a voxel's centre
    // stays in that voxel; see below).
    const std::vector<Index3> cells = lattice_path(inflated_, internal_, s, g, 1, search_floor(inflated_, hops[k], hops[k + 1]));
    if (cells.empty()) return std::nullopt;
    for (const Index3& c : cells) inner.push_back(inflated_.centre_of(c));
  }
  return inner;
}

std::optional<std::vector<Vec3>> SafeSpace::astar(const Vec3& a, const Vec3& b) const {
  const Index3 s = inflated_.index_of(a), g = inflated_.index_of(b);
  if (s == g) return std::vector<Vec3>{};
  if (have_components_.load(std::memory_order_acquire) && separated(s, g)) return std::nullopt;
  // First on the coarse lattice; its path is kept when every segment of it is free on the map's,
  // or when the hops that are not can be mended by short searches on the map's. The end cells'
  // centres are left out: a and b themselves take their place.
  if (coarse_.size() > 0) {
    const Index3 cs = coarse_.index_of(a), cg = coarse_.index_of(b);
    // Ends in different coarse components: the coarse search would exhaust one of them (over a
    // hundred ms on MBS for a viewpoint in a pocket only the map's lattice reaches, on every pair).
    // They are labelled on the first coarse search that fails.
    if (cs != cg && !(have_coarse_components_.load(std::memory_order_acquire) && coarse_separated(cs, cg))) {
      std::vector<Vec3> path;
      for (const Index3& c : lattice_path(coarse_, nullptr, cs, cg, 3, search_floor(coarse_, a, b)))
        path.push_back(coarse_.centre_of(c));
      if (path.empty()) separated_on(coarse_, cs, cg);  // labels the coarse components
      if (!path.empty() && polyline_free(a, path, b)) return std::vector<Vec3>(path.begin() + 1, path.end() - 1);
      if (!path.empty()) {
        std::optional<std::vector<Vec3>> mended = mend(a, path, b);
        if (mended) return mended;
      }
    }
  }
  const std::vector<Index3> cells = lattice_path(inflated_, internal_, s, g, 3, search_floor(inflated_, a, b));
  if (cells.empty()) {
    separated_on(inflated_, s, g);  // labels the map's components
    return std::nullopt;
  }
  // Every centre, the end voxels' too: a -> its voxel's centre stays in that voxel, and lattice
  // steps (no corner cutting) cross free voxels only, whereas a hop from a point off its voxel's
  // centre straight to the next cell's centre can clip a blocked corner (seen on a 5-million-point
  // MBS: a leg 0.09 m from the cloud).
  std::vector<Vec3> path;
  for (const Index3& c : cells) path.push_back(inflated_.centre_of(c));
  return path;
}

void SafeSpace::label_components() const {
  label_free_cells(inflated_, internal_, component_);
  have_components_.store(true, std::memory_order_release);
}

bool SafeSpace::separated(const Index3& s, const Index3& g) const { return ends_separated(inflated_, component_, s, g); }

bool SafeSpace::coarse_separated(const Index3& s, const Index3& g) const {
  return ends_separated(coarse_, coarse_component_, s, g);
}

}  // namespace fcplan
