// read_cloud: picks the parser, then applies what every format shares (cloud_io.hpp): scale, mesh
// sampling, dropping non-finite points, the local frame and the unit warnings.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "cloud_parse.hpp"
#include "fcplan/core/units.hpp"
#include "fcplan/geometry/surface_sampling.hpp"
#include "fcplan/io/cloud_io.hpp"

namespace fcplan::io {
namespace {
using detail::RawCloud;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string lower_extension(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool starts_with_line(std::string_view bytes, std::string_view word) {
  return bytes.substr(0, word.size()) == word &&
         (bytes.size() == word.size() || bytes[word.size()] == '\n' || bytes[word.size()] == '\r');
}

// By extension first; for anything else, by the first bytes.
CloudFormat detect(std::string_view bytes, const std::string& name) {
  const std::string ext = lower_extension(name);
  if (ext == ".pcd") return CloudFormat::pcd;
  if (ext == ".ply") return CloudFormat::ply;
  if (ext == ".txt" || ext == ".xyz" || ext == ".csv" || ext == ".pts" || ext == ".asc") return CloudFormat::text;
  if (starts_with_line(bytes, "ply")) return CloudFormat::ply;
  const std::string_view head = bytes.substr(0, 64);
  if (head.starts_with("# .PCD") || head.starts_with("VERSION") || head.starts_with("FIELDS")) return CloudFormat::pcd;
  const auto first = head.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && (std::isdigit(static_cast<unsigned char>(head[first])) ||
                                           head[first] == '-' || head[first] == '+' || head[first] == '.'))
    return CloudFormat::text;
  return CloudFormat::mesh;
}

void check_options(const ReadOptions& o, const std::string& name) {
  if (!(o.scale > 0.0) || !std::isfinite(o.scale))
    throw InputError(name + ": scale " + number(o.scale) + " must be a positive number (for example --scale 0.001 for millimetres)");
  if (o.offset_m && !o.offset_m->allFinite()) throw InputError(name + ": the requested local-frame offset is not finite");
}

// Mesh vertices become a surface cloud; names the file in sampling errors.
std::vector<Vec3> sample_mesh(RawCloud& raw, const std::string& name, const ReadOptions& o, CloudReadResult& r) {
  // A mesh in centimetres or millimetres is refused before sampling: at the spacing meant for
  // metres it would make far too many points, and the limit's message would point at the spacing.
  std::vector<Vec3> vertices;
  for (const Vec3& p : raw.points)
    if (p.allFinite()) vertices.push_back(p);
  if (const auto problem = units_problem(bounds_of(vertices))) throw InputError(name + ": " + *problem);
  TriangleMesh mesh{std::move(raw.points), std::move(raw.triangles)};
  SurfaceSamples s;
  try {
    s = sample_surface(mesh, o.mesh_spacing_m, o.max_mesh_points);
  } catch (const InputError& e) {
    throw InputError(name + ": " + e.what());
  }
  r.mesh_triangles = mesh.triangles.size() - s.skipped_triangles;
  if (s.skipped_triangles)
    r.warnings.push_back(std::to_string(s.skipped_triangles) + " of " + std::to_string(mesh.triangles.size()) +
                         " triangles skipped (zero area, or a NaN, infinite or absurd vertex beyond 1e8 m)");
  if (s.points.empty())
    throw InputError(name + ": the mesh's surface (" + number(s.area_m2) + " m^2 in " + std::to_string(r.mesh_triangles) +
                     " usable triangles) gives no point at --mesh-spacing " + number(o.mesh_spacing_m) +
                     " m; lower the spacing, or check the file's units (--scale)");
  return std::move(s.points);
}

constexpr double kFarthestCoordinateM = 1e8;


// A cloud too large for a structure in metres (units_problem) is refused by plan_scene, which
// names it; what is only doubtful is a warning here.
void unit_warnings(const Aabb& box, CloudReadResult& r) {
  const double largest = box.extent().maxCoeff();
  if (units_problem(box)) return;
  if (largest > 2000.0)
    r.warnings.push_back("the cloud spans " + number(largest) + " m (more than 2 km): is the file in millimetres or "
                         "centimetres? use --scale 0.001 or --scale 0.01");
  else if (largest < 0.5)
    r.warnings.push_back("the cloud spans only " + number(largest) + " m (less than 0.5 m): is the file in other units "
                         "than metres? set --scale (for example --scale 1000 for kilometres)");
}

CloudReadResult finish(RawCloud raw, const std::string& name, const ReadOptions& o) {
  CloudReadResult r;
  r.format = std::move(raw.format);
  r.encoding = std::move(raw.encoding);
  r.warnings = std::move(raw.warnings);
  const std::size_t in_file = raw.points.size();
  for (Vec3& p : raw.points) p *= o.scale;
  // No survey frame puts a point 1e8 m (a quarter of the way to the Moon) from its origin; such
  // values are corrupt data, and past them the recentring and the bounds' arithmetic overflow.
  const auto valid = [](const Vec3& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kFarthestCoordinateM; };
  // A mesh vertex as far out makes its triangles unusable (counted with the other skipped ones):
  // samples spread over 1e37 m fill the sampler's clamped cells (fuzz_ply found it, a timeout).
  if (!raw.triangles.empty())
    for (Vec3& p : raw.points)
      if (!valid(p)) p = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<Vec3> points = raw.triangles.empty() ? std::move(raw.points) : sample_mesh(raw, name, o, r);
  const auto keep = std::remove_if(points.begin(), points.end(), [&](const Vec3& p) { return !valid(p); });
  r.dropped = static_cast<std::size_t>(points.end() - keep);
  points.erase(keep, points.end());
  if (r.dropped)
    r.warnings.push_back("dropped " + std::to_string(r.dropped) + " of " + std::to_string(in_file) +
                         " points with NaN, infinite or absurd coordinates (beyond 1e8 m)");
  if (points.empty())
    throw InputError(name + ": no valid points: all " + std::to_string(in_file) +
                     " points have NaN, infinite or absurd coordinates (beyond 1e8 m from the origin; "
                     "check the file's units and --scale)");
  const Aabb box = bounds_of(points);
  unit_warnings(box, r);
  const Vec3 offset = o.offset_m ? *o.offset_m : detail::local_frame_offset(box);
  // Onto the local lattice: a cloud stored far from the origin (UTM: up to 1e7 m) loses up to half
  // an ulp there, 2^-30 m, and those last bits differ from the same cloud's near the origin. The
  // planner amplifies differences that small (a point on a voxel boundary, a tie, an optimiser's
  // stopping test): two of Pipe's points 2e-10 m apart changed its coverage path by 16 m. On the
  // lattice both frames hold the same local points, bit for bit, unless a value lies within
  // 2^-30 m of a rounding midpoint.
  for (Vec3& p : points) p = on_local_lattice(p - offset);
  r.cloud.points = std::move(points);
  r.cloud.offset_m = offset;
  return r;
}

// The whole file in one read into an uninitialised buffer: growing a string chunk by chunk cost
// more than parsing (page faults of every reallocation).
struct FileBytes {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

FileBytes read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder; expected a point cloud or mesh file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno) + "; check the path");
  const auto expected = std::filesystem::file_size(path, ec);
  FileBytes bytes;
  std::size_t capacity = ec ? 0 : static_cast<std::size_t>(expected);
  bytes.data = std::make_unique_for_overwrite<char[]>(capacity + 1);
  for (;;) {  // normally one read; loops only when the file grows while we read it (or has no size)
    bytes.size += std::fread(bytes.data.get() + bytes.size, 1, capacity + 1 - bytes.size, f);
    if (bytes.size <= capacity || std::ferror(f)) break;
    auto bigger = std::make_unique_for_overwrite<char[]>(2 * capacity + 65536);
    std::memcpy(bigger.get(), bytes.data.get(), bytes.size);
    bytes.data = std::move(bigger);
    capacity = 2 * capacity + 65535;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(path + ": read error after " + std::to_string(bytes.size) + " bytes");
  return bytes;
}

CloudReadResult read_any(std::string_view bytes, const std::string& name, const std::string& path, CloudFormat format,
                         const ReadOptions& options) {
  check_options(options, name);
  if (bytes.empty())
    throw InputError(name + ": the file is empty (0 bytes); expected a point cloud (PCD, PLY, text) or a mesh");
  if (format == CloudFormat::automatic) format = detect(bytes, name);
  switch (format) {
    case CloudFormat::pcd: return finish(detail::parse_pcd(bytes, name), name, options);
    case CloudFormat::ply: return finish(detail::parse_ply(bytes, name), name, options);
    case CloudFormat::text: return finish(detail::parse_text(bytes, name), name, options);
    default: return finish(detail::parse_mesh(bytes, name, path), name, options);
  }
}

}  // namespace

CloudReadResult read_cloud(const std::string& path, const ReadOptions& options) {
  const FileBytes bytes = read_file(path);
  return read_any(bytes.view(), path, path, CloudFormat::automatic, options);
}

CloudReadResult read_cloud_from_memory(std::string_view bytes, const std::string& name, CloudFormat format,
                                       const ReadOptions& options) {
  return read_any(bytes, name, "", format, options);
}

CloudReadResult cloud_from_points(std::vector<Vec3> points, const std::string& name, const ReadOptions& options) {
  RawCloud raw;
  raw.points = std::move(points);
  raw.format = "array";
  raw.encoding = "none";
  return finish(std::move(raw), name, options);
}

}  // namespace fcplan::io
