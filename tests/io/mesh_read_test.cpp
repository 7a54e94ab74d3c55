// Meshes through assimp (OBJ, STL ascii and binary, Collada), sampled into surface clouds.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "fcplan/io/cloud_io.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

// A closed unit cube [0,1]^3 as OBJ: 8 vertices, 6 quads (assimp triangulates them).
const char* kCubeObj =
    "# cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

bool on_cube_surface(const Vec3& p, double scale = 1.0) {
  const double tol = 1e-9 * scale;
  if ((p.array() < -tol).any() || (p.array() > scale + tol).any()) return false;
  return (p.array().abs() < tol).any() || ((p.array() - scale).abs() < tol).any();
}

void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

TEST(MeshReader, ObjCubeAreaWeightedOnTheSurface) {
  io::ReadOptions o;
  o.mesh_spacing_m = 0.1;
  const auto r = io::read_cloud_from_memory(kCubeObj, "cube.obj", io::CloudFormat::automatic, o);
  EXPECT_EQ(r.format, "mesh");
  EXPECT_EQ(r.encoding, "obj");
  EXPECT_EQ(r.mesh_triangles, 12u);
  // 6 m^2 is 600 cells of spacing^2; the sampler keeps 0.5-0.65 points per cell.
  EXPECT_GE(r.cloud.points.size(), 300u);
  EXPECT_LE(r.cloud.points.size(), 390u);
  std::array<int, 6> per_face{};
  for (const Vec3& p : r.cloud.points) {
    ASSERT_TRUE(on_cube_surface(p)) << p.transpose();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(p[a]) < 1e-9) ++per_face[static_cast<std::size_t>(2 * a)];
      if (std::abs(p[a] - 1.0) < 1e-9) ++per_face[static_cast<std::size_t>(2 * a + 1)];
    }
  }
  // Equal areas get equal shares (edge points count for two faces).
  const double mean = static_cast<double>(r.cloud.points.size()) / 6.0;
  for (int n : per_face) EXPECT_NEAR(n, mean, 0.2 * mean);
}

TEST(MeshReader, SamplingIsDeterministic) {
  const auto a = io::read_cloud_from_memory(kCubeObj, "cube.obj");
  const auto b = io::read_cloud_from_memory(kCubeObj, "cube.obj");
  EXPECT_EQ(a.cloud.points, b.cloud.points);
}

TEST(MeshReader, ScaleAppliesBeforeSampling) {
  io::ReadOptions o;
  o.scale = 10.0;  // a 10 m cube at 1 m spacing: the 1 m cube at 0.1 m, ten times larger
  o.mesh_spacing_m = 1.0;
  const auto r = io::read_cloud_from_memory(kCubeObj, "cube.obj", io::CloudFormat::automatic, o);
  io::ReadOptions unit;
  unit.mesh_spacing_m = 0.1;
  const auto small = io::read_cloud_from_memory(kCubeObj, "cube.obj", io::CloudFormat::automatic, unit);
  EXPECT_NEAR(static_cast<double>(r.cloud.points.size()), static_cast<double>(small.cloud.points.size()), 3.0);
  for (const Vec3& p : r.cloud.points) ASSERT_TRUE(on_cube_surface(p, 10.0));
}

TEST(MeshReader, AsciiStlFromAFile) {
  const auto dir = test::temp_dir("mesh-stl");
  write_file(dir / "tri.stl",
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\nvertex 0 2 0\nendloop\nendfacet\nendsolid t\n");
  io::ReadOptions o;
  o.mesh_spacing_m = 0.1;
  const auto r = io::read_cloud((dir / "tri.stl").string(), o);
  EXPECT_EQ(r.encoding, "stl");
  EXPECT_GE(r.cloud.points.size(), 100u);  // 2 m^2 = 200 cells of spacing^2
  EXPECT_LE(r.cloud.points.size(), 130u);
  for (const Vec3& p : r.cloud.points) EXPECT_NEAR(p.z(), 0.0, 1e-12);
}

TEST(MeshReader, BinaryStl) {
  std::string s(80, ' ');
  auto put = [&](auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(std::uint32_t{1});
  for (float f : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(f);
  put(std::uint16_t{0});
  io::ReadOptions o;
  o.mesh_spacing_m = 0.05;
  const auto r = io::read_cloud_from_memory(s, "t.stl", io::CloudFormat::automatic, o);
  EXPECT_GE(r.cloud.points.size(), 100u);  // 0.5 m^2 = 200 cells of spacing^2
  EXPECT_LE(r.cloud.points.size(), 130u);
}

TEST(MeshReader, ColladaNodeTransformIsApplied) {
  const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="pos"><float_array id="pos-a" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pos-a" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="vtx"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#vtx" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <matrix>1 0 0 5 0 1 0 0 0 0 1 7 0 0 0 1</matrix>
    <instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
  io::ReadOptions o;
  o.mesh_spacing_m = 0.1;
  const auto r = io::read_cloud_from_memory(dae, "t.dae", io::CloudFormat::automatic, o);
  EXPECT_GE(r.cloud.points.size(), 25u);  // 0.5 m^2 = 50 cells of spacing^2
  EXPECT_LE(r.cloud.points.size(), 40u);  // a small triangle's border holds relatively more
  for (const Vec3& p : r.cloud.points) {
    EXPECT_GE(p.x(), 5.0 - 1e-6);
    EXPECT_NEAR(p.z(), 7.0, 1e-6);
  }
}

// A building mesh in millimetres (38,000 "m" tall) is refused before it is sampled, with the
// scale that makes it a building; read with that scale, it samples.
TEST(MeshReader, AMeshInMillimetresIsRefusedWithItsScale) {
  std::string obj = "v 0 0 0\nv 20000 0 0\nv 20000 20000 0\nv 0 20000 0\n"
                    "v 0 0 38000\nv 20000 0 38000\nv 20000 20000 38000\nv 0 20000 38000\n";
  obj += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  try {
    io::read_cloud_from_memory(obj, "tower.obj");
    FAIL() << "a 38 km tower was read";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("tower.obj: ", 0), 0u) << m;
    EXPECT_NE(m.find("--scale 0.001 makes it 20 x 20 x 38 m"), std::string::npos) << m;
    EXPECT_EQ(m.find("mesh-spacing"), std::string::npos) << m;
  }
  io::ReadOptions o;
  o.scale = 0.001;
  const auto r = io::read_cloud_from_memory(obj, "tower.obj", io::CloudFormat::automatic, o);
  EXPECT_NEAR(bounds_of(r.cloud.points).extent().z(), 38.0, 1e-6);
}

}  // namespace
}  // namespace fcplan
