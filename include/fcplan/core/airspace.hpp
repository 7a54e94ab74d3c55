// Airspace (issue 21): where the flight may not go. Keep-out volumes (axis-aligned boxes and
// vertical prisms over a polygon), a fence the flight stays inside and a ceiling above home. The
// config's `airspace:` section; `--airspace FILE.geojson` (io/airspace_geojson.hpp) converts a
// geodetic file to the same value. Positions are in the plan's frame (input frame in the user's
// config, local frame once plan_scene has moved it); the ceiling is a height above home, the
// take-off point scene.start_m. Every stage keeps the drone's centre at least the drone radius from
// each limit (no viewpoint, path, corridor or trajectory sample within it).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fcplan/core/types.hpp"

namespace fcplan {

// A ring of plan-frame (x, y) vertices, closed: its last vertex repeats its first (GeoJSON's rule,
// RFC 7946 3.1.6). Either orientation; it must not cross itself.
using Ring = std::vector<std::array<double, 2>>;

// A keep-out volume: the vertical prism over `polygon` from floor_m to ceiling_m (plan-frame z).
struct KeepOutPrism {
  Ring polygon;
  double floor_m = 0.0;
  double ceiling_m = 0.0;
  bool operator==(const KeepOutPrism&) const = default;
};

struct Airspace {
  std::vector<std::array<double, 6>> keep_out_boxes_m;  // [xmin, ymin, zmin, xmax, ymax, zmax]
  std::vector<KeepOutPrism> keep_out_prisms;
  Ring fence_m;                      // the flight stays inside; empty: no fence
  std::optional<double> ceiling_m;   // the flight stays below home z + this; unset: no ceiling

  bool empty() const { return keep_out_boxes_m.empty() && keep_out_prisms.empty() && fence_m.empty() && !ceiling_m; }
  // Every height moved by dz and every position by (dx, dy) (the frames of pipeline/frame.hpp),
  // rounded onto the local lattice (core/types.hpp) when moved into the local frame.
  void translate(const Vec3& d, bool onto_local_lattice = false);

  template <class V> void visit(V&& v) {
    v("keep_out_boxes_m", keep_out_boxes_m); v("keep_out_prisms", keep_out_prisms); v("fence_m", fence_m);
    v("ceiling_m", ceiling_m);
  }
  // Names each bad entry ("airspace.keep_out_prisms[1].polygon crosses itself: edges 0 and 2").
  void validate(std::vector<std::string>& problems) const;
};

// How far p is from breaking the airspace: the smallest signed distance to any limit, positive where
// p is allowed (outside every keep-out, inside the fence, below the ceiling), negative by how deep
// it is in; +infinity without limits. `limit` (when given) gets the nearest limit's key
// ("airspace.keep_out_boxes_m[0]"). `home_z` is the take-off height the ceiling is counted from.
double airspace_margin_m(const Airspace& airspace, const Vec3& p, double home_z, std::string* limit = nullptr);

// The problems of one ring, each message starting with `key`: fewer than four positions, open
// (last != first), a vertex repeated at once, no area, crossing itself, a coordinate not finite.
void validate_ring(const Ring& ring, const std::string& key, std::vector<std::string>& problems);

// ---- planar geometry of rings (shared by validation, the voxel map and the readers) -------------

// Whether (x, y) lies inside the closed ring (even-odd rule; boundary points count either way).
bool ring_contains(const Ring& ring, double x, double y);
// Distance from (x, y) to the ring's boundary.
double ring_boundary_distance(const Ring& ring, double x, double y);
// Distance between the ring's boundary and the axis-aligned rectangle [lo, hi] (0 where they meet).
double ring_rectangle_distance(const Ring& ring, const std::array<double, 2>& lo, const std::array<double, 2>& hi);
// The first pair of non-adjacent edges that cross or touch, as edge indices; {-1, -1} when none.
std::array<int, 2> ring_self_intersection(const Ring& ring);
// Twice the signed area (positive counter-clockwise).
double ring_twice_area(const Ring& ring);

}  // namespace fcplan
