// Every malformed input gives an InputError that names the file, where (line or byte) and what
// was expected; checked by substring so the messages stay specific.
#include <gtest/gtest.h>

#include <limits>

#include "fcplan/io/cloud_io.hpp"

namespace fcplan {
namespace {

// The InputError message of reading `bytes` as `name` (fails the test when it reads fine).
std::string error_of(const std::string& bytes, const std::string& name, io::ReadOptions o = {}) {
  try {
    io::read_cloud_from_memory(bytes, name, io::CloudFormat::automatic, o);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO ERROR";
}

#define EXPECT_ERROR(bytes, name, ...)                                               \
  do {                                                                               \
    const std::string msg_ = error_of(bytes, name);                                  \
    for (const char* part_ : {__VA_ARGS__})                                          \
      EXPECT_NE(msg_.find(part_), std::string::npos) << "missing \"" << part_ << "\" in: " << msg_; \
  } while (0)

std::string pcd_header(const std::string& data, std::size_t points, const std::string& fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n") {
  return "VERSION 0.7\n" + fields + "WIDTH " + std::to_string(points) + "\nHEIGHT 1\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

std::vector<Vec3> ten() {
  std::vector<Vec3> p;
  for (int i = 0; i < 10; ++i) p.emplace_back(i, 2 * i, 3 * i);
  return p;
}

std::string pcd(const std::string& encoding) { return io::pcd_bytes(ten(), io::PcdWriteOptions::with_encoding(encoding)); }

TEST(BadPcd, EmptyFile) { EXPECT_ERROR("", "a.pcd", "a.pcd", "empty (0 bytes)"); }

TEST(BadPcd, ZeroPoints) { EXPECT_ERROR(pcd_header("ascii", 0), "a.pcd", "a.pcd:9:", "zero points"); }

TEST(BadPcd, UnknownEncoding) { EXPECT_ERROR(pcd_header("lzma", 3), "a.pcd", "a.pcd:9:", "unknown DATA encoding \"lzma\"", "expected ascii, binary or binary_compressed"); }

TEST(BadPcd, UnknownFieldType) {
  EXPECT_ERROR(pcd_header("ascii", 1, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F X\n") + "1 2 3\n", "a.pcd", "a.pcd:4:",
               "field \"z\" has unknown TYPE \"X\"", "expected F (float), I (signed) or U (unsigned)");
}

TEST(BadPcd, UnsupportedFloatSize) {
  EXPECT_ERROR(pcd_header("binary", 1, "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n"), "a.pcd", "a.pcd:4:", "SIZE 2", "expected SIZE 4 or 8");
}

TEST(BadPcd, MissingCoordinateField) {
  EXPECT_ERROR(pcd_header("ascii", 1, "FIELDS x y intensity\nSIZE 4 4 4\nTYPE F F F\n") + "1 2 3\n", "a.pcd", "a.pcd:2:",
               "lacks x, y or z", "x y intensity");
}

TEST(BadPcd, SizeListTooShort) {
  EXPECT_ERROR(pcd_header("ascii", 1, "FIELDS x y z\nSIZE 4 4\nTYPE F F F\n"), "a.pcd", "a.pcd:3:", "SIZE lists 2 entries for 3 FIELDS");
}

TEST(BadPcd, WidthTimesHeightDisagreesWithPoints) {
  const std::string h = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5\nHEIGHT 2\nPOINTS 9\nDATA ascii\n";
  EXPECT_ERROR(h, "a.pcd", "a.pcd:7:", "WIDTH * HEIGHT = 10 but POINTS = 9");
}

TEST(BadPcd, NoDataLine) { EXPECT_ERROR("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", "a.pcd", "a.pcd:4:", "without a DATA line"); }

TEST(BadPcd, GarbageHeaderLine) { EXPECT_ERROR("VERSION 0.7\nhello world\n", "a.pcd", "a.pcd:2:", "not a PCD header line"); }

TEST(BadPcd, AsciiHeaderClaimsMorePointsThanTheFileHolds) {
  std::string s = pcd("ascii");
  s.replace(s.find("POINTS 10"), 9, "POINTS 12").replace(s.find("WIDTH 10"), 8, "WIDTH 12");
  EXPECT_ERROR(s, "a.pcd", "a.pcd:", "ends after 10 points but the header's POINTS says 12");
}

TEST(BadPcd, AsciiHeaderClaimsFewerPoints) {
  std::string s = pcd("ascii");
  s.replace(s.find("POINTS 10"), 9, "POINTS 8").replace(s.find("WIDTH 10"), 8, "WIDTH 8");
  EXPECT_ERROR(s, "a.pcd", "a.pcd:20:", "more points than the header's POINTS 8");
}

TEST(BadPcd, AsciiLineWithTooFewValues) {
  EXPECT_ERROR(pcd_header("ascii", 2) + "1 2 3\n4 5\n", "a.pcd", "a.pcd:11:", "expected 3 values", "found 2");
}

TEST(BadPcd, AsciiValueNotANumber) {
  EXPECT_ERROR(pcd_header("ascii", 2) + "1 2 3\n4 5 six\n", "a.pcd", "a.pcd:11:", "field \"z\" is not a number: \"six\"");
}

TEST(BadPcd, TruncatedBinaryBlock) {
  const std::string s = pcd("binary");
  EXPECT_ERROR(s.substr(0, s.size() - 5), "a.pcd", "a.pcd: byte", "truncated", "needs 120 bytes", "9 whole points");
}

TEST(BadPcd, BinaryHeaderClaimsFewerPoints) {
  std::string s = pcd("binary");
  s.replace(s.find("POINTS 10"), 9, "POINTS 7").replace(s.find("WIDTH 10"), 8, "WIDTH 7");
  EXPECT_ERROR(s, "a.pcd", "a.pcd: byte", "more than the header's POINTS 7");
}

TEST(BadPcd, TruncatedCompressedBlock) {
  const std::string s = pcd("binary_compressed");
  EXPECT_ERROR(s.substr(0, s.size() - 3), "a.pcd", "a.pcd: byte", "binary_compressed block is truncated");
  EXPECT_ERROR(s.substr(0, s.find("DATA") + 24), "a.pcd", "a.pcd: byte", "truncated", "two 4-byte sizes");
}

TEST(BadPcd, CompressedHeaderLiesAboutPointCount) {
  std::string s = pcd("binary_compressed");
  s.replace(s.find("POINTS 10"), 9, "POINTS 11").replace(s.find("WIDTH 10"), 8, "WIDTH 11");
  EXPECT_ERROR(s, "a.pcd", "a.pcd: byte", "declares 120 uncompressed bytes", "needs 132", "lies about the point count");
}

TEST(BadPcd, CorruptLzfData) {
  std::string s = pcd("binary_compressed");
  const std::size_t data = s.find("DATA binary_compressed\n") + 23 + 8;
  for (std::size_t i = data; i < s.size(); ++i) s[i] = static_cast<char>(0xE0);  // back references before the start
  EXPECT_ERROR(s, "a.pcd", "a.pcd: byte", "corrupt LZF data");
}

TEST(BadPcd, AllPointsNan) {
  std::vector<Vec3> p(4, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_ERROR(io::pcd_bytes(p), "a.pcd", "a.pcd", "no valid points", "all 4 points");
}

TEST(BadPly, NotAPlyFile) { EXPECT_ERROR("plx\nformat ascii 1.0\n", "a.ply", "a.ply:1:", "expected \"ply\" on the first line"); }

TEST(BadPly, UnknownFormat) {
  EXPECT_ERROR("ply\nformat binary_middle_endian 1.0\n", "a.ply", "a.ply:2:", "unknown PLY format", "binary_little_endian");
}

TEST(BadPly, UnknownPropertyType) {
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\n", "a.ply", "a.ply:4:", "unknown property type \"half\"");
}

TEST(BadPly, NoEndHeader) {
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "a.ply", "a.ply:4:", "without end_header");
}

TEST(BadPly, NoVertexElement) {
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n", "a.ply", "a.ply:5:", "no vertex element");
}

TEST(BadPly, MissingCoordinate) {
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "a.ply",
               "a.ply:3:", "lacks property x, y or z");
}

const std::string kAsciiHeader = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

// fuzz_ply found the second one read with the first's property layout (a heap overflow under ASan).
TEST(BadPly, SecondVertexElement) {
  EXPECT_ERROR(kAsciiHeader + "element vertex 1\nproperty float x\nend_header\n0 0 0\n1 0 0\n0 1 0\n5\n", "a.ply",
               "a.ply:7:", "a second \"vertex\" element (the first is on line 3)");
}

TEST(BadPly, SecondFaceElement) {
  EXPECT_ERROR(kAsciiHeader + "element face 1\nproperty list uchar int vertex_indices\nelement face 1\n"
               "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n",
               "a.ply", "a.ply:9:", "a second \"face\" element (the first is on line 7)");
}

TEST(BadPly, AsciiEndsEarly) {
  EXPECT_ERROR(kAsciiHeader + "end_header\n0 0 0\n1 0 0\n", "a.ply", "a.ply:9:", "ends inside vertex 2 of 3");
}

TEST(BadPly, AsciiDataAfterTheLastElement) {
  EXPECT_ERROR(kAsciiHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n", "a.ply", "a.ply:11:", "after the last element");
}

TEST(BadPly, AsciiNotANumber) {
  EXPECT_ERROR(kAsciiHeader + "end_header\n0 0 0\n1 zero 0\n0 1 0\n", "a.ply", "a.ply:9:", "y of vertex 1 is not a number: \"zero\"");
}

TEST(BadPly, FaceIndexOutOfRange) {
  EXPECT_ERROR(kAsciiHeader + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
               "a.ply", "a.ply:13:", "refers to vertex 3", "numbered 0 to 2");
}

TEST(BadPly, TruncatedBinary) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  s += std::string(30, '\1');
  EXPECT_ERROR(s, "a.ply", "a.ply: byte", "truncated", "vertex 2 of 3 needs 12 bytes");
}

TEST(BadPly, BinaryTrailingData) {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  s += std::string(12, '\0') + std::string(12, '\1');
  EXPECT_ERROR(s, "a.ply", "a.ply: byte", "12 bytes after the last element");
}

TEST(BadText, TooFewColumns) { EXPECT_ERROR("1 2 3\n4 5\n", "a.xyz", "a.xyz:2:", "expected at least 3 values (x y z) but found 2"); }

TEST(BadText, NotANumber) { EXPECT_ERROR("1,2,3\n4,five,6\n", "a.csv", "a.csv:2:", "y (column 2) is not a number: \"five\""); }

TEST(BadText, HeaderWithoutCoordinates) { EXPECT_ERROR("a,b,c\n1,2,3\n", "a.csv", "a.csv:1:", "a header naming columns x, y and z"); }

TEST(BadText, DeclaredCountDisagrees) { EXPECT_ERROR("3\n1 2 3\n4 5 6\n", "a.pts", "a.pts:1:", "declares 3 points but the file holds 2"); }

TEST(BadText, OnlyComments) { EXPECT_ERROR("# nothing\n\n# here\n", "a.txt", "a.txt:3:", "no points"); }

TEST(BadMesh, UnreadableFile) {
  EXPECT_ERROR(std::string("\x01\x02\x03\x04garbage\x7f", 12), "a.bin", "a.bin", "not a readable point cloud or mesh",
               "expected PCD, PLY, text");
}

TEST(BadMesh, ObjWithoutFaces) { EXPECT_ERROR("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "a.obj", "a.obj: not a readable", "contains no faces"); }

TEST(BadMesh, ObjWithOnlyLines) {
  EXPECT_ERROR("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n", "a.obj", "a.obj: the mesh has no triangles (2 point or line primitives)");
}

TEST(BadOptions, ScaleMustBePositive) {
  io::ReadOptions o;
  o.scale = 0.0;
  const std::string msg = error_of("1 2 3\n", "a.txt", o);
  EXPECT_NE(msg.find("a.txt: scale 0 must be a positive number"), std::string::npos) << msg;
}

TEST(BadOptions, MeshSpacingMustBePositive) {
  io::ReadOptions o;
  o.mesh_spacing_m = -1.0;
  const std::string msg = error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a.obj", o);
  EXPECT_NE(msg.find("a.obj: mesh sampling spacing -1 m must be positive"), std::string::npos) << msg;
}

TEST(BadOptions, MeshTooSmallForTheSpacing) {
  io::ReadOptions o;
  o.mesh_spacing_m = 10.0;
  const std::string msg = error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a.obj", o);
  EXPECT_NE(msg.find("gives no point at --mesh-spacing 10 m"), std::string::npos) << msg;
}

TEST(BadFile, MissingPathNamesIt) {
  try {
    io::read_cloud("/nonexistent/cloud.pcd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cloud.pcd: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fcplan

namespace fcplan {
namespace {

// What the fuzz targets check of a found input (given as hex): it reads as some finite points, or
// gives an InputError.
void expect_points_or_error(const std::string& hex, const std::string& name) {
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
  try {
    const auto r = io::read_cloud_from_memory(bytes, name);
    EXPECT_FALSE(r.cloud.points.empty());
    for (const Vec3& p : r.cloud.points) EXPECT_TRUE(p.allFinite());
  } catch (const InputError&) {
  }
}

// Inputs shaped like what a fuzzer tries: huge counts that hold no data must stay cheap.
TEST(Robustness, PlyElementWithoutPropertiesAndAHugeCount) {
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const std::string s = std::string("ply\nformat ") + format +
                          " 1.0\nelement junk 68719476736\nelement vertex 1\nproperty uchar x\nproperty uchar y\n"
                          "property uchar z\nend_header\n" + (std::string(format) == "ascii" ? "1 2 3\n" : "\x01\x02\x03");
    const auto r = io::read_cloud_from_memory(s, "a.ply");
    EXPECT_EQ(r.cloud.points, std::vector<Vec3>{Vec3(1, 2, 3)});
  }
}

TEST(Robustness, PcdAsciiWithAHugeCountDoesNotAllocatePerValue) {
  const std::string s = "FIELDS f x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 100000 1 1 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_ERROR(s, "a.pcd", "a.pcd:8:", "expected 100003 values");
}

TEST(Robustness, PcdHugePointCountWithATinyBlock) {
  const std::string s = "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 4000000000\nHEIGHT 16\nDATA binary\n123";
  EXPECT_ERROR(s, "a.pcd", "a.pcd: byte", "truncated");
}

// Regression: fuzz_ply found this binary big-endian PLY with faces whose sampling hit undefined
// behaviour (a hash cell index out of range of int64; see SurfaceSampling.TriangleFarFromTheOrigin).
TEST(Robustness, FuzzPlyFacesFarFromTheOrigin) {
  const std::string hex =
      "706c790a666f726d61742062696e6172795f6269675f656e6469616e20312e300a636f6d6d656e7420736565640a656c656d"
      "656e742076657274657820340a70726f706572747920666c6f617420780a70726f706572747920646f75626c6520790a7072"
      "6f7065727479207563686172207265640a70726f7065727479206c69737420756368617220696e7420746167730a70726f70"
      "6572747920666c6f6174207a0a656c656d656e74206661636520320a70726f7065727479206c697374207563686172207569"
      "6e74207665727465785f696e64696365730a656e645f6865616465720a000000000000000000000000000500c80002000000"
      "06000000003f800000400000000000c8000200000000050000000640400000bfc000003fd0000000000000c8020000000500"
      "0000064080000040000000c008000000f1ffffff0200000005000000063f8000000300000000000000010000000204000000"
      "00000000010000000200000003";
  expect_points_or_error(hex, "crash.ply");
}

TEST(BadPcd, AllPointsAbsurdlyFar) {
  EXPECT_ERROR("1e308 0 0\n1.7e308 0 0\n", "a.xyz", "a.xyz", "no valid points", "all 2 points", "beyond 1e8 m");
}

// Finite but absurd coordinates are dropped like NaN ones: recentring on them overflowed to
// infinity (fuzz_pcd found it with doubles near 1e308; the CI run of 2026-12-15 failed on it).
TEST(Robustness, AbsurdCoordinatesAreDroppedWithAWarning) {
  const auto r = io::read_cloud_from_memory("1e308 0 0\n1.7e308 0 0\n1 2 3\n2 3 4\n", "a.xyz");
  ASSERT_EQ(r.cloud.points.size(), 2u);
  EXPECT_EQ(r.dropped, 2u);
  for (const Vec3& p : r.cloud.points) EXPECT_TRUE(p.allFinite());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("dropped 2 of 4 points"), std::string::npos) << r.warnings.back();
}

TEST(Robustness, FuzzPcdDoublesNearTheLargestFinite) {
  const std::string hex =
      "23202e50434420370a4649454c44532078205f2079207a0a53495a4520382031203820380a5459504520462055204620460a"
      "434f554e5420312034203120310a574944544820340a48454947485420310a56494557504f494e5420302030207020312030"
      "203020300a504f494e545320340a444154412062696e6172790a0000000000faeffffffffffffa0000000000000000000000"
      "000000000000000000ffffff00f03f0000000000000000000000400400000000000040f8ffffffffff07400000000062692c"
      "0000000000d0000000000040040010400017ffff000000000040f8ffffffffff0740000008c0000000000000f03f";
  expect_points_or_error(hex, "crash.pcd");
}

// Regression: fuzz_ply found this mesh with vertices near 1e37 m, whose samples all fell into the
// sampler's clamped cells: thinning became quadratic (a 13 s timeout). Such vertices now make
// their triangles unusable, as NaN ones do.
TEST(Robustness, FuzzPlyMeshVerticesAbsurdlyFar) {
  const std::string hex =
      "706c790a666f726d61742062696e6172795f6c6974746c655f656e6469616e20312e300a636f6d6d656e7420736565640a65"
      "6c656d656e742076657274657820340a70726f706572747920666c6f617420780a70726f706572747920646f75626c652079"
      "0a70726f7065727479207563686172207265640a70726f7065727479206c69737420756368617220696e7420746167730a70"
      "726f706572747920666c6f6174207a0a656c656d656e74206661636520320a70726f7065727479206c697374207563686172"
      "2075696e74207665727465785f696e64696365730a656e645f6865616465720a000000000000000000000000c80205000000"
      "0600000000000000000080000006000000000000000000803efffffb0100000340c8020500000006000000000040400000c0"
      "bf000000000000d03fc80205000000060005000000ffff0205000000060000000000823f0300000000010000000200000004"
      "00000000010000000200000003000000";
  expect_points_or_error(hex, "timeout.ply");
}

}  // namespace
}  // namespace fcplan
