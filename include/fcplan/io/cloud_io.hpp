// Reading surface clouds: PCD (ascii, binary, binary_compressed), PLY (ascii, binary both endians),
// plain text "x y z", and meshes through assimp (OBJ, STL, PLY with faces, DAE, ...) sampled into a
// surface cloud. Writing PLY point clouds, coloured clouds and line sets, and PCD files.
//
// What every reader guarantees
// - Coordinates are parsed as double, multiplied by ReadOptions::scale, then checked: points with a
//   NaN, infinite or absurd (beyond 1e8 m) coordinates are dropped, counted in CloudReadResult::dropped and named in a warning.
// - Local frame. When some coordinate axis holds values beyond 1e4 m in magnitude (a georeferenced
//   cloud, for example UTM x ~ 500000, y ~ 4000000), that axis is recentred: cloud.offset_m holds the
//   centre of the bounds rounded to 100 m on that axis (0 on the other axes) and the stored points are
//   the input minus the offset, so that float-precision stages keep centimetres. A point of the input
//   frame is `local + cloud.offset_m`; every result (viewpoints, paths) is converted back the same way.
//   ReadOptions::offset_m forces a given offset instead (to read an evaluation cloud into the frame of
//   the input cloud).
// - The local coordinates lie on the lattice of kLocalLatticeM (core/types.hpp, 2^-28 m): the same
//   cloud read from any frame within 1.6e7 m of the origin gives the same local points, bit for
//   bit, and so the same plan (cloud_read.cpp says why).
// - A warning when the largest extent suggests a wrong unit (> 2 km: millimetres? < 0.5 m: too small).
// - Anything malformed is an fcplan::InputError whose message names the file, the line (text formats)
//   or byte offset (binary formats) and what was expected: an empty file, zero points, a truncated
//   binary block, a header whose point count disagrees with the data, an unknown DATA encoding or
//   field type. Never a crash and never a silently wrong cloud.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fcplan/core/error.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan::io {

struct ReadOptions {
  double scale = 1.0;            // multiply coordinates (0.001 for a file in millimetres)
  double mesh_spacing_m = 0.2;   // meshes are sampled into points about this far apart (sample_surface)
  std::optional<Vec3> offset_m;  // use this local-frame offset instead of choosing one (see above)
  std::size_t max_mesh_points = 50'000'000;  // area / spacing^2 above this is an InputError (raise the spacing)
};

struct CloudReadResult {
  SurfaceCloud cloud;            // local frame; cloud.offset_m restores the input frame
  std::size_t dropped = 0;       // NaN / infinite / beyond-1e8-m points removed
  std::string format;            // "pcd", "ply", "text", "mesh"
  std::string encoding;          // "ascii", "binary", "binary_compressed", "binary_little_endian", ...
                                 // for "mesh": the importer's format ("obj", "stl", "dae", ...)
  std::size_t mesh_triangles = 0;  // > 0 when the file was a mesh whose surface was sampled
  std::vector<std::string> warnings;
};

// The reader to use; `automatic` decides by extension, then by content.
enum class CloudFormat { automatic, pcd, ply, text, mesh };

// Reads any supported file, by extension and content. Throws InputError naming the file, the line
// or byte offset, and what was expected.
CloudReadResult read_cloud(const std::string& path, const ReadOptions& options = {});

// The same from bytes in memory (tests, fuzzing). `name` names the source in messages, and its
// extension guides `automatic` and tells the mesh importer the format.
CloudReadResult read_cloud_from_memory(std::string_view bytes, const std::string& name,
                                       CloudFormat format = CloudFormat::automatic,
                                       const ReadOptions& options = {});

// Points given in memory (a numpy array from Python) checked and framed as a reader's: the same
// drops, warnings and local-frame offset. `name` names the source in messages.
CloudReadResult cloud_from_points(std::vector<Vec3> points, const std::string& name, const ReadOptions& options = {});

// ---- writers (all throw InputError naming the path when it cannot be written) -------------------
using Rgb = std::array<std::uint8_t, 3>;

// Binary little-endian PLY. Coordinates are written as float, or as double when some magnitude
// exceeds 1e4 (input-frame coordinates of a georeferenced cloud).
void write_ply_points(const std::string& path, const std::vector<Vec3>& points);
// Points with one colour each (`colours.size() == points.size()`).
void write_ply_points(const std::string& path, const std::vector<Vec3>& points, const std::vector<Rgb>& colours);
// A line set: vertices (coloured when `vertex_colours` is not empty) and an `edge` element of vertex
// index pairs (vertex1, vertex2), as CloudCompare, MeshLab and Open3D read it.
void write_ply_lines(const std::string& path, const std::vector<Vec3>& vertices,
                     const std::vector<std::pair<int, int>>& edges, const std::vector<Rgb>& vertex_colours);

// A distinct colour for index i (subspaces, branches); the sequence repeats after 20 entries.
Rgb palette(int i);

// One field of a PCD file. Fields named x, y and z take their values from the points; a field named
// "_" is padding (written as zeros); any other field takes `values` (count values per point).
struct PcdField {
  PcdField(std::string name_, char type_ = 'F', int size_ = 4, int count_ = 1, std::vector<double> values_ = {})
      : name(std::move(name_)), type(type_), size(size_), count(count_), values(std::move(values_)) {}
  std::string name;
  char type = 'F';            // 'F' float, 'I' signed, 'U' unsigned
  int size = 4;               // bytes per element: F 4 or 8; I and U 1, 2, 4 or 8
  int count = 1;              // elements per point
  std::vector<double> values; // points.size() * count values, point after point
};

struct PcdWriteOptions {
  std::string encoding = "binary";  // "ascii", "binary" or "binary_compressed"
  static PcdWriteOptions with_encoding(std::string e) {
    PcdWriteOptions o;
    o.encoding = std::move(e);
    return o;
  }
  // The fields in file order; the default is x y z as F4.
  std::vector<PcdField> fields = {{"x"}, {"y"}, {"z"}};
  // Padding fields "_" are left out of binary_compressed files, as PCL does.
};

// The bytes of a PCD file, and the file itself. Throws InputError for an inconsistent field list.
std::string pcd_bytes(const std::vector<Vec3>& points, const PcdWriteOptions& options = {});
void write_pcd(const std::string& path, const std::vector<Vec3>& points, const PcdWriteOptions& options = {});

}  // namespace fcplan::io
