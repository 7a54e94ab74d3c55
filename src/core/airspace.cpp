#include "fcplan/core/airspace.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fcplan {
namespace {

using P2 = std::array<double, 2>;

double cross(const P2& o, const P2& a, const P2& b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }

double point_segment_distance(double x, double y, const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((x - a[0]) * dx + (y - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - (a[0] + t * dx), y - (a[1] + t * dy));
}

double point_rectangle_distance(const P2& p, const P2& lo, const P2& hi) {
  const double dx = std::max({lo[0] - p[0], 0.0, p[0] - hi[0]});
  const double dy = std::max({lo[1] - p[1], 0.0, p[1] - hi[1]});
  return std::hypot(dx, dy);
}

// Whether segment a-b meets the rectangle (Liang-Barsky clipping).
bool segment_meets_rectangle(const P2& a, const P2& b, const P2& lo, const P2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const double d[2] = {b[0] - a[0], b[1] - a[1]};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Two disjoint convex sets in the plane are nearest at a vertex of one of them.
double segment_rectangle_distance(const P2& a, const P2& b, const P2& lo, const P2& hi) {
  if (segment_meets_rectangle(a, b, lo, hi)) return 0.0;
  double d = std::min(point_rectangle_distance(a, lo, hi), point_rectangle_distance(b, lo, hi));
  for (const P2& c : {lo, hi, P2{lo[0], hi[1]}, P2{hi[0], lo[1]}}) d = std::min(d, point_segment_distance(c[0], c[1], a, b));
  return d;
}

bool segments_meet(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto on = [](const P2& p, const P2& q, const P2& r) {  // r on segment p-q, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) || (d4 == 0 && on(a, b, d));
}

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void validate_ring(const Ring& ring, const std::string& key, std::vector<std::string>& problems) {
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (!std::isfinite(ring[i][0]) || !std::isfinite(ring[i][1])) {
      problems.push_back(key + " vertex " + std::to_string(i) + " is not two finite numbers [x, y], got [" +
                         text(ring[i][0]) + ", " + text(ring[i][1]) + "]");
      return;
    }
  if (ring.size() < 4) {
    problems.push_back(key + " has " + std::to_string(ring.size()) +
                       " vertices: a ring needs at least three corners and its first vertex again at the end");
    return;
  }
  if (ring.front() != ring.back()) {
    problems.push_back(key + " is an open ring: its last vertex [" + text(ring.back()[0]) + ", " + text(ring.back()[1]) +
                       "] must repeat its first [" + text(ring.front()[0]) + ", " + text(ring.front()[1]) + "]");
    return;
  }
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    if (ring[i] == ring[i + 1]) {
      problems.push_back(key + " repeats vertex " + std::to_string(i) + " [" + text(ring[i][0]) + ", " +
                         text(ring[i][1]) + "] at once; remove the duplicate");
      return;
    }
  if (!(std::abs(ring_twice_area(ring)) > 1e-9)) {
    problems.push_back(key + " encloses no area (its vertices lie on one line)");
    return;
  }
  const auto [e1, e2] = ring_self_intersection(ring);
  if (e1 >= 0)
    problems.push_back(key + " crosses itself: edge " + std::to_string(e1) + " meets edge " + std::to_string(e2) +
                       "; give the outline without crossings");
}

double ring_twice_area(const Ring& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) a += ring[i][0] * ring[i + 1][1] - ring[i + 1][0] * ring[i][1];
  return a;
}

bool ring_contains(const Ring& ring, double x, double y) {
  bool in = false;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    const P2& a = ring[i];
    const P2& b = ring[i + 1];
    if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) in = !in;
  }
  return in;
}

double ring_boundary_distance(const Ring& ring, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) d = std::min(d, point_segment_distance(x, y, ring[i], ring[i + 1]));
  return d;
}

double ring_rectangle_distance(const Ring& ring, const P2& lo, const P2& hi) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < ring.size() && d > 0.0; ++i)
    d = std::min(d, segment_rectangle_distance(ring[i], ring[i + 1], lo, hi));
  return d;
}

std::array<int, 2> ring_self_intersection(const Ring& ring) {
  const int n = static_cast<int>(ring.size()) - 1;  // edges
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // the closing edge meets the first at vertex 0
      if (segments_meet(ring[i], ring[i + 1], ring[j], ring[j + 1])) return {i, j};
    }
  return {-1, -1};
}

void Airspace::translate(const Vec3& d, bool onto_local_lattice) {
  const auto add = [&](double& v, double dv) { v = onto_local_lattice ? on_local_lattice(v + dv) : v + dv; };
  for (auto& b : keep_out_boxes_m)
    for (int k = 0; k < 6; ++k) add(b[k], d[k % 3]);
  const auto move = [&](Ring& ring) {
    for (auto& v : ring) add(v[0], d.x()), add(v[1], d.y());
  };
  for (auto& p : keep_out_prisms) {
    move(p.polygon);
    add(p.floor_m, d.z());
    add(p.ceiling_m, d.z());
  }
  move(fence_m);
}

void Airspace::validate(std::vector<std::string>& problems) const {
  for (std::size_t i = 0; i < keep_out_boxes_m.size(); ++i) {
    const auto& b = keep_out_boxes_m[i];
    const std::string key = "airspace.keep_out_boxes_m[" + std::to_string(i) + "]";
    if (!std::all_of(b.begin(), b.end(), [](double v) { return std::isfinite(v); })) {
      problems.push_back(key + " must be six finite numbers [xmin, ymin, zmin, xmax, ymax, zmax]");
      continue;
    }
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (!(b[k] < b[k + 3]))
        problems.push_back(key + ": " + kAxis[k] + "min = " + text(b[k]) + " is not below " + kAxis[k] +
                           "max = " + text(b[k + 3]) + "; the box is [xmin, ymin, zmin, xmax, ymax, zmax]");
  }
  for (std::size_t i = 0; i < keep_out_prisms.size(); ++i) {
    const KeepOutPrism& p = keep_out_prisms[i];
    const std::string key = "airspace.keep_out_prisms[" + std::to_string(i) + "]";
    validate_ring(p.polygon, key + ".polygon", problems);
    if (!std::isfinite(p.floor_m) || !std::isfinite(p.ceiling_m))
      problems.push_back(key + ": floor_m and ceiling_m must be finite numbers, got " + text(p.floor_m) + " and " +
                         text(p.ceiling_m));
    else if (!(p.floor_m < p.ceiling_m))
      problems.push_back(key + ": floor_m = " + text(p.floor_m) + " is not below ceiling_m = " + text(p.ceiling_m));
  }
  if (!fence_m.empty()) validate_ring(fence_m, "airspace.fence_m", problems);
  if (ceiling_m && !(*ceiling_m > 0.0 && std::isfinite(*ceiling_m)))
    problems.push_back("airspace.ceiling_m must be a height > 0 above home, got " + text(*ceiling_m));
}

namespace {

// Signed distance to a box, positive outside.
double box_signed_distance(const std::array<double, 6>& b, const Vec3& p) {
  Vec3 out, in;
  for (int k = 0; k < 3; ++k) {
    out[k] = std::max({b[k] - p[k], 0.0, p[k] - b[k + 3]});
    in[k] = std::min(p[k] - b[k], b[k + 3] - p[k]);
  }
  const double outside = out.norm();
  return outside > 0.0 ? outside : -in.minCoeff();
}

// Signed distance to a prism, positive outside.
double prism_signed_distance(const KeepOutPrism& prism, const Vec3& p) {
  const bool in_xy = ring_contains(prism.polygon, p.x(), p.y());
  const double edge = ring_boundary_distance(prism.polygon, p.x(), p.y());
  const double dz_out = std::max({prism.floor_m - p.z(), 0.0, p.z() - prism.ceiling_m});
  if (in_xy && dz_out == 0.0) return -std::min({edge, p.z() - prism.floor_m, prism.ceiling_m - p.z()});
  return std::hypot(in_xy ? 0.0 : edge, dz_out);
}

}  // namespace

double airspace_margin_m(const Airspace& a, const Vec3& p, double home_z, std::string* limit) {
  double best = std::numeric_limits<double>::infinity();
  const auto keep = [&](double d, const char* key, int index) {
    if (!(d < best)) return;
    best = d;
    if (limit) *limit = std::string("airspace.") + key + (index >= 0 ? "[" + std::to_string(index) + "]" : "");
  };
  for (std::size_t i = 0; i < a.keep_out_boxes_m.size(); ++i)
    keep(box_signed_distance(a.keep_out_boxes_m[i], p), "keep_out_boxes_m", static_cast<int>(i));
  for (std::size_t i = 0; i < a.keep_out_prisms.size(); ++i)
    keep(prism_signed_distance(a.keep_out_prisms[i], p), "keep_out_prisms", static_cast<int>(i));
  if (!a.fence_m.empty()) {
    const double edge = ring_boundary_distance(a.fence_m, p.x(), p.y());
    keep(ring_contains(a.fence_m, p.x(), p.y()) ? edge : -edge, "fence_m", -1);
  }
  if (a.ceiling_m) keep(home_z + *a.ceiling_m - p.z(), "ceiling_m", -1);
  return best;
}

}  // namespace fcplan
