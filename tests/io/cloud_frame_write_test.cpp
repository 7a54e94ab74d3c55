// What read_cloud does for every format (scale, local frame of georeferenced clouds, unit warnings)
// and the PLY writers (read back through read_cloud).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "fcplan/core/units.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

std::string text_cloud(const std::vector<Vec3>& pts) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3& p : pts) s << p.x() << " " << p.y() << " " << p.z() << "\n";
  return s.str();
}

bool has_warning(const io::CloudReadResult& r, const std::string& part) {
  for (const auto& w : r.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(LocalFrame, GeoreferencedCloudIsRecentredWithARoundedOffset) {
  // UTM-like coordinates with millimetre detail that float could not hold (ulp at 4e6 is 0.25 m).
  const std::vector<Vec3> pts = {{500012.345, 4000123.456, 52.001}, {500051.112, 4000188.789, 80.5}, {500030.0, 4000150.25, 60.25}};
  const auto r = io::read_cloud_from_memory(text_cloud(pts), "utm.xyz");
  // Bounds centre (500031.7, 4000156.1, -) rounded to 100 m; z (below 1e4) is left alone.
  EXPECT_EQ(r.cloud.offset_m, Vec3(500000.0, 4000200.0, 0.0));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR((r.cloud.points[i] + r.cloud.offset_m - pts[i]).norm(), 0.0, 1e-6);
    EXPECT_LT(r.cloud.points[i].head<2>().cwiseAbs().maxCoeff(), 100.0);
    // The local points survive a round trip through float to the millimetre.
    EXPECT_NEAR((r.cloud.points[i].cast<float>().cast<double>() - r.cloud.points[i]).norm(), 0.0, 1e-5);
  }
  EXPECT_TRUE(r.warnings.empty());
}

TEST(LocalFrame, RequestedOffsetIsUsed) {
  io::ReadOptions o;
  o.offset_m = Vec3(500000.0, 4000000.0, 10.0);
  const auto r = io::read_cloud_from_memory("500001 4000002 13\n", "utm.xyz", io::CloudFormat::automatic, o);
  EXPECT_EQ(r.cloud.offset_m, *o.offset_m);
  EXPECT_EQ(r.cloud.points[0], Vec3(1, 2, 3));
}

TEST(LocalFrame, SmallCloudsKeepTheirFrame) {
  const auto r = io::read_cloud_from_memory("1 2 3\n9000 -9000 4\n", "a.xyz");
  EXPECT_TRUE(r.cloud.offset_m.isZero());
  EXPECT_EQ(r.cloud.points[1], Vec3(9000, -9000, 4));
}

// A structure in millimetres reads (plan_scene refuses it, naming the scale: units_problem);
// one only doubtful, a 3 km cloud, is a warning of the reader's.
TEST(Scale, MultipliesCoordinatesAndSilencesTheUnitWarning) {
  const std::string mm = "0 0 0\n20000 5000 30000\n";  // a 30 m structure in millimetres
  const auto raw = io::read_cloud_from_memory(mm, "mm.xyz");
  const auto problem = units_problem(bounds_of(raw.cloud.points));
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("--scale 0.001 makes it 20 x 5 x 30 m"), std::string::npos) << *problem;
  EXPECT_TRUE(raw.warnings.empty()) << "the refusal is plan_scene's, not a second warning";
  const auto bridge = io::read_cloud_from_memory("0 0 0\n3000 20 50\n", "bridge.xyz");
  EXPECT_TRUE(has_warning(bridge, "--scale 0.001"));
  io::ReadOptions o;
  o.scale = 0.001;
  const auto r = io::read_cloud_from_memory(mm, "mm.xyz", io::CloudFormat::automatic, o);
  EXPECT_EQ(r.cloud.points[1], Vec3(20, 5, 30));
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Scale, TinyExtentWarns) {
  const auto r = io::read_cloud_from_memory("0 0 0\n0.1 0.2 0.3\n", "km.xyz");
  EXPECT_TRUE(has_warning(r, "less than 0.5 m"));
}

TEST(PlyWriter, PointsRoundTripThroughReadCloud) {
  const auto dir = test::temp_dir("ply-writer");
  const std::vector<Vec3> pts = {{1.5, -2.25, 3}, {4, 5, 6.125}, {-7, 8, 9}};
  io::write_ply_points((dir / "p.ply").string(), pts);
  const auto r = io::read_cloud((dir / "p.ply").string());
  EXPECT_EQ(r.encoding, "binary_little_endian");
  EXPECT_EQ(r.cloud.points, pts);

  std::vector<io::Rgb> colours = {io::palette(0), io::palette(1), io::palette(2)};
  io::write_ply_points((dir / "c.ply").string(), pts, colours);
  EXPECT_EQ(io::read_cloud((dir / "c.ply").string()).cloud.points, pts);
  EXPECT_THROW(io::write_ply_points((dir / "bad.ply").string(), pts, {io::palette(0)}), InputError);
}

TEST(PlyWriter, LargeCoordinatesAreWrittenAsDouble) {
  const auto dir = test::temp_dir("ply-writer-double");
  const std::vector<Vec3> pts = {{500000.123, 4000000.456, 1}, {500001.5, 4000001.5, 2}};
  io::write_ply_points((dir / "g.ply").string(), pts);
  const auto r = io::read_cloud((dir / "g.ply").string());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR((r.cloud.points[i] + r.cloud.offset_m - pts[i]).norm(), 0.0, 1e-9);
}

TEST(PlyWriter, LineSetHasVerticesAndEdges) {
  const auto dir = test::temp_dir("ply-lines");
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const std::string path = (dir / "l.ply").string();
  io::write_ply_lines(path, v, {{0, 1}, {1, 2}}, {io::palette(3), io::palette(3), io::palette(4)});
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(bytes.find("element edge 2\nproperty int vertex1\nproperty int vertex2\n"), std::string::npos);
  // 3 vertices x (12 + 3) bytes, 2 edges x 8 bytes after the header.
  EXPECT_EQ(bytes.size() - (bytes.find("end_header\n") + 11), 3u * 15u + 2u * 8u);
  EXPECT_EQ(io::read_cloud(path).cloud.points, v);  // the reader skips the edge element
  EXPECT_THROW(io::write_ply_lines(path, v, {{0, 3}}, {}), InputError);
}

TEST(Palette, TwentyDistinctColoursThenRepeats) {
  std::set<io::Rgb> seen;
  for (int i = 0; i < 20; ++i) seen.insert(io::palette(i));
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(io::palette(20), io::palette(0));
  EXPECT_EQ(io::palette(-1), io::palette(19));
}

}  // namespace
}  // namespace fcplan
