#include "fcplan/scenes/synthetic.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "fcplan/core/error.hpp"

namespace fcplan::scenes {
namespace {

constexpr double kPi = std::numbers::pi;

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// An orthonormal pair perpendicular to `axis`.
void perpendicular_basis(const Vec3& axis, Vec3& u, Vec3& v) {
  const Vec3 helper = std::abs(axis.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  u = axis.cross(helper).normalized();
  v = axis.cross(u).normalized();
}

// Points of one tube's side and caps at roughly `spacing` apart.
void add_tube(const Tube& t, double spacing, std::vector<Vec3>& out) {
  const Vec3 axis = (t.b - t.a).normalized();
  const double length = (t.b - t.a).norm();
  Vec3 u, v;
  perpendicular_basis(axis, u, v);
  const int around = std::max(8, static_cast<int>(std::round(2.0 * kPi * t.radius_m / spacing)));
  const int along = std::max(2, static_cast<int>(std::round(length / spacing)) + 1);
  for (int i = 0; i < along; ++i) {
    const Vec3 c = t.a + axis * (length * i / (along - 1));
    for (int j = 0; j < around; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5 * (i % 2)) / around;
      out.push_back(c + t.radius_m * (std::cos(phi) * u + std::sin(phi) * v));
    }
  }
  auto cap = [&](const Vec3& c) {
    const int rings = static_cast<int>(std::floor(t.radius_m / spacing));
    out.push_back(c);
    for (int r = 1; r <= rings; ++r) {
      const double rr = t.radius_m * r / (rings + 1);
      const int n = std::max(6, static_cast<int>(std::round(2.0 * kPi * rr / spacing)));
      for (int j = 0; j < n; ++j) {
        const double phi = 2.0 * kPi * j / n;
        out.push_back(c + rr * (std::cos(phi) * u + std::sin(phi) * v));
      }
    }
  };
  if (t.cap_a) cap(t.a);
  if (t.cap_b) cap(t.b);
}

void add_grid_face(const Vec3& origin, const Vec3& e1, const Vec3& e2, double spacing, std::vector<Vec3>& out) {
  const int n1 = std::max(2, static_cast<int>(std::round(e1.norm() / spacing)) + 1);
  const int n2 = std::max(2, static_cast<int>(std::round(e2.norm() / spacing)) + 1);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) out.push_back(origin + e1 * (double(i) / (n1 - 1)) + e2 * (double(j) / (n2 - 1)));
}

}  // namespace

std::vector<Vec3> sample_tubes(const std::vector<Tube>& tubes, double spacing_m) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < tubes.size(); ++k) {
    std::vector<Vec3> part;
    add_tube(tubes[k], spacing_m, part);
    for (const Vec3& p : part) {
      bool inside_other = false;
      for (std::size_t o = 0; o < tubes.size() && !inside_other; ++o)
        if (o != k && distance_to_segment(p, tubes[o].a, tubes[o].b) < tubes[o].radius_m - 1e-6) inside_other = true;
      if (!inside_other) out.push_back(p);
    }
  }
  return out;
}

void add_box_surface(const Box& b, double spacing, std::vector<Vec3>& out) {
  const Vec3 d = b.max - b.min;
  const Vec3 ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  add_grid_face(b.min, ex, ez, spacing, out);                  // y = min
  add_grid_face(b.min + ey, ex, ez, spacing, out);             // y = max
  add_grid_face(b.min, ey, ez, spacing, out);                  // x = min
  add_grid_face(b.min + ex, ey, ez, spacing, out);             // x = max
  add_grid_face(b.min + ez, ex, ey, spacing, out);             // top
  if (b.bottom) add_grid_face(b.min, ex, ey, spacing, out);
}

void add_ground(double z, const Vec3& centre, double half, double spacing, std::vector<Vec3>& out) {
  add_grid_face(Vec3(centre.x() - half, centre.y() - half, z), Vec3(2 * half, 0, 0), Vec3(0, 2 * half, 0), spacing, out);
}

SyntheticScene cylinder(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "cylinder";
  s.tubes = {{Vec3(0, 0, 0), Vec3(0, 0, o.length_m), o.radius_m}};
  s.points = sample_tubes(s.tubes, o.spacing_m);
  s.expected_branches = 1;
  s.start_m = Vec3(o.radius_m + 10.0, 0, 0);
  return s;
}

SyntheticScene t_junction(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "t_junction";
  const double L = o.length_m;
  s.tubes = {{Vec3(-L, 0, 0), Vec3(L, 0, 0), o.radius_m}, {Vec3(0, 0, 0), Vec3(0, L, 0), o.radius_m, false, true}};
  s.points = sample_tubes(s.tubes, o.spacing_m);
  s.expected_branches = 3;
  s.start_m = Vec3(0, -(o.radius_m + 10.0), 0);
  return s;
}

SyntheticScene cross(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "cross";
  const double L = o.length_m;
  s.tubes = {{Vec3(-L, 0, 0), Vec3(L, 0, 0), o.radius_m}, {Vec3(0, -L, 0), Vec3(0, L, 0), o.radius_m}};
  s.points = sample_tubes(s.tubes, o.spacing_m);
  s.expected_branches = 4;
  s.start_m = Vec3(L * 0.5, L * 0.5, 0);
  return s;
}

SyntheticScene l_bend(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "l_bend";
  const double L = o.length_m;
  // The two tubes overlap at the corner so that the union is closed there.
  s.tubes = {{Vec3(0, 0, 0), Vec3(L, 0, 0), o.radius_m, true, true}, {Vec3(0, 0, 0), Vec3(0, L, 0), o.radius_m, true, true}};
  s.points = sample_tubes(s.tubes, o.spacing_m);
  // The corner caps fall inside the other tube and are dropped; the outer corner stays open by a
  // quarter wedge, as a mitred pipe bend scanned from outside would look.
  s.expected_branches = 2;
  s.start_m = Vec3(L * 0.5, L * 0.5, 0);
  return s;
}

SyntheticScene box_building(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "box_building";
  const double L = o.length_m;
  s.boxes = {{Vec3(-L / 2, -L / 4, 0), Vec3(L / 2, L / 4, L)}};
  add_box_surface(s.boxes[0], o.spacing_m, s.points);
  // The ground around the building, outside its footprint.
  std::vector<Vec3> ground;
  add_ground(0.0, Vec3::Zero(), L, o.spacing_m * 2.0, ground);
  for (const Vec3& p : ground)
    if (std::abs(p.x()) > L / 2 || std::abs(p.y()) > L / 4) s.points.push_back(p);
  s.expected_branches = 1;
  s.has_ground = true;
  s.ground_z_m = 0.0;
  s.start_m = Vec3(0, -(L / 4 + 10.0), 2.0);
  return s;
}

SyntheticScene tower(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "tower";
  const double L = o.length_m;
  const double H = 1.5 * L;
  s.tubes = {{Vec3(0, 0, 0), Vec3(0, 0, H), o.radius_m},
             {Vec3(0, 0, 0.8 * H), Vec3(0.6 * L, 0, 0.8 * H), o.radius_m * 0.6, false, true},
             {Vec3(0, 0, 0.8 * H), Vec3(-0.6 * L, 0, 0.8 * H), o.radius_m * 0.6, false, true}};
  s.points = sample_tubes(s.tubes, o.spacing_m);
  s.expected_branches = 4;  // the mast below the arms, the mast above, two arms
  s.start_m = Vec3(0, -(o.radius_m + 10.0), 1.0);
  return s;
}

namespace {

bool in_closed_box(const Vec3& p, const Box& b) {
  constexpr double tol = 1e-6;
  return (p.array() >= b.min.array() - tol).all() && (p.array() <= b.max.array() + tol).all();
}

// The surfaces of solid boxes joined into one solid: a face point on or inside another box is not
// on the union's surface (a pier's top under the girder, the girder's top under the deck).
void add_solid_union(const std::vector<Box>& solids, double spacing, std::vector<Vec3>& out) {
  for (std::size_t k = 0; k < solids.size(); ++k) {
    std::vector<Vec3> part;
    add_box_surface(solids[k], spacing, part);
    for (const Vec3& p : part) {
      bool hidden = false;
      for (std::size_t o = 0; o < solids.size() && !hidden; ++o) hidden = o != k && in_closed_box(p, solids[o]);
      if (!hidden) out.push_back(p);
    }
  }
}

}  // namespace

SyntheticScene box_girder(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "box_girder";
  const double L = o.length_m;
  const Box deck{Vec3(-L, -3.0, 8.0), Vec3(L, 3.0, 8.5), true};
  const Box girder{Vec3(-L + 1.0, -1.5, 6.0), Vec3(L - 1.0, 1.5, 8.0), true};
  const Box pier_a{Vec3(-L / 2 - 0.75, -0.75, 0.0), Vec3(-L / 2 + 0.75, 0.75, 6.0)};
  const Box pier_b{Vec3(L / 2 - 0.75, -0.75, 0.0), Vec3(L / 2 + 0.75, 0.75, 6.0)};
  s.boxes = {deck, girder, pier_a, pier_b};
  add_solid_union(s.boxes, o.spacing_m, s.points);
  // The girder is a closed box with 0.6 m walls (thicker than the metric's unoccluding block
  // around a point): a scan of its model holds its inner faces too, facing space no drone reaches.
  add_box_surface({Vec3(-L + 1.6, -0.9, 6.6), Vec3(L - 1.6, 0.9, 7.4), true}, o.spacing_m, s.points);
  s.has_ground = true;
  s.ground_z_m = 0.0;
  s.start_m = Vec3(0, -13.0, 2.0);
  return s;
}

SyntheticScene canopy(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "canopy";
  const double L = o.length_m;
  // A roof 40 m by 25 m and 0.4 m thick, its underside 3.6 m above the ground: seen only from
  // under it, closer than 3.6 m less the ground's safe height, where a scene this size puts its
  // viewpoints farther out.
  const Box roof{Vec3(-1.25 * L, -0.8 * L, 3.6), Vec3(1.25 * L, 0.8 * L, 4.0), true};
  s.boxes = {roof};
  add_box_surface(roof, o.spacing_m, s.points);
  for (double x : {-L, -L / 3, L / 3, L})
    for (double y : {-0.6 * L, 0.0, 0.6 * L}) s.tubes.push_back({Vec3(x, y, 0.0), Vec3(x, y, 3.6), 0.2, false, false});
  for (const Vec3& p : sample_tubes(s.tubes, o.spacing_m)) s.points.push_back(p);
  s.has_ground = true;
  s.ground_z_m = 0.0;
  s.start_m = Vec3(0, -(0.8 * L + 10.0), 2.0);
  return s;
}

SyntheticScene lattice_tower(const SceneOptions& o) {
  SyntheticScene s;
  s.name = "lattice_tower";
  const double H = 1.25 * o.length_m, half = 1.5, bay = 2.5;
  const Vec3 corner[4] = {Vec3(-half, -half, 0), Vec3(half, -half, 0), Vec3(half, half, 0), Vec3(-half, half, 0)};
  const Vec3 up(0, 0, 1);
  for (const Vec3& c : corner) s.tubes.push_back({c, c + H * up, 0.12});
  // Each bay: a horizontal member on every side at its top and a diagonal across every side.
  for (double z = 0.0; z + bay <= H + 1e-9; z += bay)
    for (int k = 0; k < 4; ++k) {
      const Vec3 a = corner[k], b = corner[(k + 1) % 4];
      s.tubes.push_back({a + (z + bay) * up, b + (z + bay) * up, 0.06});
      s.tubes.push_back({a + z * up, b + (z + bay) * up, 0.06});
    }
  s.points = sample_tubes(s.tubes, std::min(o.spacing_m, 0.1));
  s.has_ground = true;
  s.ground_z_m = 0.0;
  s.start_m = Vec3(0, -(half + 10.0), 2.0);
  return s;
}

std::vector<std::string> scene_names() {
  return {"cylinder", "t_junction", "cross", "l_bend", "box_building", "tower", "box_girder", "canopy", "lattice_tower"};
}

SyntheticScene make_scene(const std::string& name, const SceneOptions& o) {
  if (name == "cylinder") return cylinder(o);
  if (name == "t_junction") return t_junction(o);
  if (name == "cross") return cross(o);
  if (name == "l_bend") return l_bend(o);
  if (name == "box_building") return box_building(o);
  if (name == "tower") return tower(o);
  if (name == "box_girder") return box_girder(o);
  if (name == "canopy") return canopy(o);
  if (name == "lattice_tower") return lattice_tower(o);
  std::string valid;
  for (const auto& n : scene_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown synthetic scene \"" + name + "\"; choose one of: " + valid);
}

}  // namespace fcplan::scenes
