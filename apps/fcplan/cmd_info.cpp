// `fcplan info CLOUD`: what was read from a cloud or mesh file: point count, dropped points, format,
// encoding, bounds, extent, median point spacing and the reader's warnings (with --json, one object).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/core/units.hpp"
#include "fcplan/geometry/point_spacing.hpp"
#include "fcplan/io/cloud_io.hpp"

namespace fcplan::app {
namespace {

struct InfoFlags {
  std::string cloud;
  bool json = false;
  io::ReadOptions read;
};

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

std::string text(const Vec3& v, const char* sep = "  ") {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3f%s%.3f%s%.3f", v.x(), sep, v.y(), sep, v.z());
  return buf;
}

int run(const InfoFlags& f) {
  const auto start = std::chrono::steady_clock::now();
  io::CloudReadResult r = io::read_cloud(f.cloud, f.read);
  const double read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const Aabb box = bounds_of(r.cloud.points);
  const double spacing = median_spacing(r.cloud.points, 20000);
  if (const auto problem = units_problem(box)) r.warnings.push_back(*problem + " (fcplan plan refuses it)");
  // Bounds are reported in the input frame (local + offset), as the file holds them.
  const Vec3 min = box.min + r.cloud.offset_m, max = box.max + r.cloud.offset_m;
  if (f.json) {
    nlohmann::json j = {{"file", f.cloud},        {"format", r.format},         {"encoding", r.encoding},
                        {"points", r.cloud.points.size()}, {"dropped", r.dropped}, {"bounds_min", vec(min)},
                        {"bounds_max", vec(max)}, {"extent", vec(box.extent())}, {"offset", vec(r.cloud.offset_m)},
                        {"spacing_m", spacing},   {"mesh_triangles", r.mesh_triangles}, {"warnings", r.warnings},
                        {"read_ms", read_ms}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "file      " << f.cloud << "\n"
            << "format    " << r.format << " (" << r.encoding << ")\n";
  if (r.mesh_triangles) std::cout << "mesh      " << r.mesh_triangles << " triangles sampled\n";
  std::cout << "points    " << r.cloud.points.size() << "\n"
            << "dropped   " << r.dropped << " (NaN or infinite)\n"
            << "bounds    min " << text(min) << "  max " << text(max) << " m\n"
            << "extent    " << text(box.extent(), " x ") << " m\n";
  if (!r.cloud.offset_m.isZero()) std::cout << "offset    " << text(r.cloud.offset_m) << " m (local frame = input - offset)\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", spacing);
  std::cout << "spacing   " << buf << " m (median nearest-neighbour distance)\n";
  std::snprintf(buf, sizeof buf, "%.1f", read_ms);
  std::cout << "read in   " << buf << " ms\n";
  for (const auto& w : r.warnings) std::cout << "warning   " << w << "\n";
  return 0;
}

}  // namespace

void register_info(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe a point cloud or mesh file: points, bounds, spacing");
  auto f = std::make_shared<InfoFlags>();
  cmd->add_option("cloud", f->cloud, "PCD, PLY, text x y z, or a mesh (OBJ, STL, DAE, ...)")->required();
  cmd->add_flag("--json", f->json, "Print one JSON object (keys points, dropped, bounds_min, bounds_max, spacing_m, ...)");
  cmd->add_option("--scale", f->read.scale, "Multiply coordinates (0.001 for a file in millimetres)")
      ->check(positive_number());
  cmd->add_option("--mesh-spacing", f->read.mesh_spacing_m, "Surface sampling spacing for meshes, in metres")
      ->check(positive_number());
  cmd->callback([f] {
    const int rc = guarded([&] { return run(*f); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
