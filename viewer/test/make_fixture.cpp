// A synthetic plan of the tower scene (scenes::tower) written as view.html, for the viewer's browser
// tests (viewer/test/run.mjs) and its screenshot. Everything here is computed simply and knowingly:
// the subspaces are the tower's four parts, the skeleton their axes, the viewpoints rings around each
// axis, the path visits them part by part, the trajectory stops at every viewpoint with a trapezoidal
// speed profile, and the first-seen times come from the shared visibility model (geometry/visibility.hpp)
// at the coverage metric's 1 s poses.
//
// With --sorties, the same flight as a plan of two sorties (issue 22): its first half flown by
// drone 1 from 0 s, its second half by drone 2 from 5 s, so that both are in the air together; no
// photos, and the first-seen times from io::add_visibility over both.
//
//   fcplan_view_fixture OUT.html [--spacing M] [--sorties]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/visibility.hpp"
#include "fcplan/io/plan_view.hpp"
#include "fcplan/io/view_html.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace {

using namespace fcplan;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The tower's parts: 0 the mast below the arms, 1 the mast above, 2 the +x arm, 3 the -x arm.
int part_of(const Vec3& p, double mast_radius, double arm_z) {
  if (std::abs(p.x()) > mast_radius + 1e-6) return p.x() > 0 ? 2 : 3;
  return p.z() < arm_z ? 0 : 1;
}

// The skeleton: each part's axis as a chain of vertices about 1 m apart, sharing the joint.
Skeleton tower_skeleton(double H, double arm_z, double arm_len) {
  Skeleton s;
  s.vertices.push_back(Vec3(0, 0, arm_z));  // the joint, vertex 0
  s.joints = {0};
  auto chain = [&](const Vec3& from, const Vec3& to, bool from_joint) {
    std::vector<int> c;
    const int n = std::max(2, static_cast<int>(std::round((to - from).norm())));
    for (int i = 0; i <= n; ++i) {
      if (i == 0 && from_joint) {
        c.push_back(0);
        continue;
      }
      if (i == n && !from_joint) {
        c.push_back(0);
        continue;
      }
      s.vertices.push_back(from + (to - from) * (double(i) / n));
      c.push_back(static_cast<int>(s.vertices.size()) - 1);
    }
    for (std::size_t k = 1; k < c.size(); ++k) s.edges.push_back({c[k - 1], c[k]});
    s.branches.push_back(c);
  };
  chain(Vec3(0, 0, 0), Vec3(0, 0, arm_z), false);
  chain(Vec3(0, 0, arm_z), Vec3(0, 0, H), true);
  chain(Vec3(0, 0, arm_z), Vec3(arm_len, 0, arm_z), true);
  chain(Vec3(0, 0, arm_z), Vec3(-arm_len, 0, arm_z), true);
  return s;
}

// Rings of viewpoints around each part's axis at `radius`, looking at the axis; the rings alternate
// direction so that the path zig-zags instead of jumping back.
std::vector<io::ViewData::Viewpoint> ring_viewpoints(double H, double arm_z, double arm_len, double radius,
                                                     const Camera& camera) {
  std::vector<io::ViewData::Viewpoint> out;
  auto add = [&](const Vec3& eye, const Vec3& target, int part) {
    io::ViewData::Viewpoint v;
    v.pose.position = eye;
    look_at(eye, target, v.pose.pitch_rad, v.pose.yaw_rad);
    v.pose.pitch_rad = camera.clamp_pitch(v.pose.pitch_rad);
    v.subspace = part;
    out.push_back(v);
  };
  const double pi = std::numbers::pi;
  int ring = 0;
  for (double z : {3.0, 9.0, 15.0}) {
    for (int k = 0; k < 6; ++k) {
      const double a = 2 * pi * (ring % 2 ? 5 - k : k) / 6 + pi / 6;
      add(Vec3(radius * std::cos(a), radius * std::sin(a), z), Vec3(0, 0, z), 0);
    }
    ++ring;
  }
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * pi * k / 6 + pi / 6;
    add(Vec3(radius * std::cos(a), radius * std::sin(a), H - 1.0), Vec3(0, 0, H - 2.0), 1);
  }
  add(Vec3(0, 0, H + radius - 1.5), Vec3(0, 0, H), 1);
  for (int side : {1, -1}) {
    const double x = side * (arm_len * 0.55 + 1.0);
    for (int k = 0; k < 4; ++k) {
      const double a = 2 * pi * k / 4 + pi / 4;
      add(Vec3(x, radius * std::cos(a), arm_z + radius * std::sin(a)), Vec3(x, 0, arm_z), side > 0 ? 2 : 3);
    }
  }
  return out;
}

// The flight: stop at every waypoint, accelerate at a_max up to v_max between them (trapezoid, or
// triangle on short legs), turn the camera linearly along each leg.
std::vector<io::ViewData::Sample> fly(const std::vector<Waypoint>& path, double v_max, double a_max, double dt) {
  std::vector<io::ViewData::Sample> out;
  double t0 = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Pose& a = path[k - 1].pose;
    const Pose& b = path[k].pose;
    const double len = (b.position - a.position).norm();
    const double v_peak = std::min(v_max, std::sqrt(a_max * len));
    const double t_acc = v_peak / a_max;
    const double t_cruise = (len - v_peak * t_acc) / v_peak;
    const double T = 2 * t_acc + std::max(0.0, t_cruise);
    for (double t = (k == 1 ? 0.0 : dt); t <= T + 1e-9; t += dt) {
      double s, v;  // distance along the leg and speed
      if (t < t_acc) {
        s = 0.5 * a_max * t * t;
        v = a_max * t;
      } else if (t < T - t_acc) {
        s = 0.5 * v_peak * t_acc + v_peak * (t - t_acc);
        v = v_peak;
      } else {
        const double r = std::max(0.0, T - t);
        s = len - 0.5 * a_max * r * r;
        v = a_max * r;
      }
      const double f = len > 0 ? std::clamp(s / len, 0.0, 1.0) : 1.0;
      io::ViewData::Sample smp;
      smp.t_s = t0 + t;
      smp.pose.position = a.position + f * (b.position - a.position);
      smp.pose.pitch_rad = a.pitch_rad + f * (b.pitch_rad - a.pitch_rad);
      smp.pose.yaw_rad = wrap_angle(a.yaw_rad + f * angle_diff(b.yaw_rad, a.yaw_rad));
      smp.speed_mps = v;
      out.push_back(smp);
    }
    t0 += std::round(T / dt) * dt;
  }
  return out;
}

// Appends the leg to `to`, with pass-through points where the straight leg would pass closer than
// `clear_m` to the cloud: the leg's closest sample is pushed out of the structure (away from the
// centre of the points around it) until clear. A toy stand-in for the planner's collision-free
// search, enough for a plausible picture.
void add_leg(const KdTree& tree, const Pose& from, const Waypoint& to, double clear_m, int depth,
             std::vector<Waypoint>& path) {
  const Vec3 a = from.position, b = to.pose.position;
  const int steps = std::max(2, static_cast<int>(std::ceil((b - a).norm() / 0.25)));
  double worst = std::numeric_limits<double>::infinity();
  Vec3 at = a;
  for (int s = 1; s < steps; ++s) {
    const Vec3 p = a + (b - a) * (double(s) / steps);
    const double d = std::sqrt(tree.nearest(p).distance_sq);
    if (d < worst) worst = d, at = p;
  }
  if (worst >= clear_m || depth == 0) {
    path.push_back(to);
    return;
  }
  Vec3 centre = Vec3::Zero();
  const auto around = tree.radius(at, 3.0);
  for (const auto& nb : around) centre += tree.points()[nb.index];
  Vec3 dir = around.empty() ? Vec3::UnitZ() : Vec3(at - centre / double(around.size()));
  dir = dir.norm() > 1e-6 ? dir.normalized() : Vec3::UnitZ();
  Waypoint via{to.pose, -1};
  via.pose.position = at;
  while (std::sqrt(tree.nearest(via.pose.position).distance_sq) < 1.5 * clear_m) via.pose.position += 0.5 * dir;
  add_leg(tree, from, via, clear_m, depth - 1, path);
  add_leg(tree, via.pose, to, clear_m, depth - 1, path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.html [--spacing M] [--sorties]\n", argv[0]);
    return 2;
  }
  scenes::SceneOptions options;
  bool sorties = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--spacing" && i + 1 < argc) options.spacing_m = std::atof(argv[++i]);
    if (std::string(argv[i]) == "--sorties") sorties = true;
  }
  const auto t_start = Clock::now();
  const scenes::SyntheticScene scene = scenes::tower(options);
  const double H = 1.5 * options.length_m, arm_z = 0.8 * H, arm_len = 0.6 * options.length_m;
  PlannerConfig config;
  const Camera camera(config.camera);

  io::ViewData d;
  d.title = "tower (synthetic)";
  d.subtitle = "viewer test fixture \u00b7 " + std::to_string(scene.points.size()) + " points";
  d.set_camera(config.camera);
  d.points = scene.points;

  // "Decomposition": the parts and their axes, known by construction.
  auto t0 = Clock::now();
  for (const Vec3& p : scene.points) d.point_subspace.push_back(part_of(p, options.radius_m, arm_z));
  d.set_skeleton(tower_skeleton(H, arm_z, arm_len));
  const double decomposition_ms = ms_since(t0);

  // Viewpoints, and the points each sees through the shared visibility model.
  t0 = Clock::now();
  const VoxelGrid occupancy = occupancy_grid(scene.points, 0.2);  // the metric's grid
  d.viewpoints = ring_viewpoints(H, arm_z, arm_len, options.radius_m + 6.0, camera);
  std::vector<char> seen_by_viewpoints(scene.points.size(), 0);
  for (auto& v : d.viewpoints) {
    const CameraFrame f = CameraFrame::of(v.pose.pitch_rad, v.pose.yaw_rad);
    v.seen_points = 0;
    for (std::size_t i = 0; i < scene.points.size(); ++i)
      if (sees(camera, f, v.pose.position, occupancy, scene.points[i])) {
        ++v.seen_points;
        seen_by_viewpoints[i] = 1;
      }
  }
  const double viewpoints_ms = ms_since(t0);

  // The path: the start, the viewpoints part by part, and home again, around the structure.
  t0 = Clock::now();
  const KdTree tree(scene.points);
  Pose home;
  home.position = scene.start_m;
  home.yaw_rad = std::numbers::pi / 2;
  d.path.push_back({home, -1});
  for (std::size_t i = 0; i < d.viewpoints.size(); ++i)
    add_leg(tree, d.path.back().pose, {d.viewpoints[i].pose, static_cast<int>(i)}, 2.5, 4, d.path);
  add_leg(tree, d.path.back().pose, {home, -1}, 2.5, 4, d.path);
  const double planning_ms = ms_since(t0);
  const double path_total_ms = ms_since(t_start);

  t0 = Clock::now();
  d.trajectory = fly(d.path, config.limits.v_max_mps, config.limits.a_max_mps2, config.trajectory.sample_dt_s);
  const double trajectory_ms = ms_since(t0);

  // First-seen times at the poses every eval.every_s, and the figures of the report.
  const double inf = std::numeric_limits<double>::infinity();
  d.first_seen_s.assign(scene.points.size(), inf);
  double next = 0.0, length = 0.0, clearance = inf;
  for (std::size_t k = 0; k < d.trajectory.size(); ++k) {
    const auto& s = d.trajectory[k];
    if (k > 0) length += (s.pose.position - d.trajectory[k - 1].pose.position).norm();
    clearance = std::min(clearance, std::sqrt(tree.nearest(s.pose.position).distance_sq));
    if (s.t_s + 1e-9 < next) continue;
    next += config.eval.every_s;
    const CameraFrame f = CameraFrame::of(s.pose.pitch_rad, s.pose.yaw_rad);
    for (std::size_t i = 0; i < scene.points.size(); ++i)
      if (d.first_seen_s[i] == inf && sees(camera, f, s.pose.position, occupancy, scene.points[i]))
        d.first_seen_s[i] = s.t_s;
  }
  // A photo every 2 s of flight, and how many of them see each point (the same visibility test).
  d.photo_views.assign(scene.points.size(), 0);
  for (double t = 0.0; t <= d.trajectory.back().t_s; t += 2.0) {
    const auto& s = *std::lower_bound(d.trajectory.begin(), d.trajectory.end(), t,
                                      [](const auto& sample, double x) { return sample.t_s < x; });
    d.photos.push_back({s.t_s, s.pose});
    const CameraFrame f = CameraFrame::of(s.pose.pitch_rad, s.pose.yaw_rad);
    for (std::size_t i = 0; i < scene.points.size(); ++i)
      if (sees(camera, f, s.pose.position, occupancy, scene.points[i])) ++d.photo_views[i];
  }
  std::size_t seen = 0, seen_vp = 0;
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    seen += d.first_seen_s[i] < inf;
    seen_vp += seen_by_viewpoints[i];
  }
  // Why the viewpoints miss a point, by a rule a test can see: within 0.5 m of the ground it faces
  // the ground (enclosed, 4), anything else a safe pose would have seen (not_chosen, 0).
  d.unseen_reason.assign(scene.points.size(), 255);
  for (std::size_t i = 0; i < scene.points.size(); ++i)
    if (!seen_by_viewpoints[i]) d.unseen_reason[i] = scene.points[i].z() < scene.ground_z_m + 0.5 ? 4 : 0;
  const double n = static_cast<double>(scene.points.size());
  d.report = {
      {"schema_version", 1},
      {"fixture", "viewer/test/make_fixture.cpp"},
      {"counts", {{"points", scene.points.size()}, {"subspaces", 4}, {"viewpoints", d.viewpoints.size()}}},
      {"timings_ms",
       {{"decomposition", decomposition_ms}, {"viewpoints", viewpoints_ms}, {"planning", planning_ms},
        {"trajectory", trajectory_ms}, {"path_total", path_total_ms}}},
      {"metrics",
       {{"trajectory_coverage", 100.0 * seen / n}, {"viewpoint_coverage", 100.0 * seen_vp / n},
        {"path_length_m", length}, {"execution_time_s", d.trajectory.back().t_s}, {"min_clearance_m", clearance},
        {"unsafe_samples", 0}}},
  };
  if (sorties) {
    const std::size_t mid = d.trajectory.size() / 2;
    const double shift = 5.0 - d.trajectory[mid].t_s;
    io::ViewData::Sortie first{1, 1, 0.0, d.trajectory[mid].t_s, {d.trajectory.begin(), d.trajectory.begin() + mid + 1}};
    io::ViewData::Sortie second{2, 2, 5.0, d.trajectory.back().t_s - d.trajectory[mid].t_s,
                                {d.trajectory.begin() + mid, d.trajectory.end()}};
    for (auto& s : second.trajectory) s.t_s += shift;
    d.sorties = {first, second};
    d.trajectory.clear();
    d.photos.clear();
    d.photo_views.clear();
    d.first_seen_s.clear();
    io::add_visibility(d, config);
    d.report["metrics"].erase("trajectory_coverage");
  }
  const std::filesystem::path out(argv[1]);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  try {
    io::write_view_html(out, d);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("%s: %zu points, %zu viewpoints, %zu trajectory samples, trajectory coverage %.2f %%\n", argv[1],
              scene.points.size(), d.viewpoints.size(), d.trajectory.size(), 100.0 * seen / n);
  return 0;
}
