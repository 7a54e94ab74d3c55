// PCD reading on files the tests write: every encoding, F4 and F8 coordinates, extra fields in any
// order, COUNT > 1, padding "_", integer fields, organised clouds, NaN points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fcplan/io/cloud_io.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using io::PcdField;
using io::PcdWriteOptions;

// A small irregular cloud whose coordinates are exact in float.
std::vector<Vec3> sample_points(std::size_t n = 50) {
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < n; ++i)
    p.emplace_back(0.25 * static_cast<double>(i), -3.5 + 0.125 * static_cast<double>(i % 7), 10.0 + 0.5 * static_cast<double>(i % 5));
  return p;
}

std::vector<double> ramp(std::size_t n, double step) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = step * static_cast<double>(i % 200);
  return v;
}

io::CloudReadResult read_pcd(const std::string& bytes) {
  return io::read_cloud_from_memory(bytes, "test.pcd");
}

void expect_points(const std::vector<Vec3>& got, const std::vector<Vec3>& want, double tol = 0.0) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_LE((got[i] - want[i]).norm(), tol) << "point " << i;
}

// Extra fields of every kind, coordinates in the middle and out of order, padding between.
PcdWriteOptions rich_fields(std::size_t n, const std::string& encoding, int coordinate_size) {
  PcdWriteOptions o;
  o.encoding = encoding;
  const char F = 'F';
  o.fields = {{"intensity", F, 4, 1, ramp(n, 0.5)},
              {"z", F, coordinate_size},
              {"_", 'U', 1, 4},
              {"rgb", 'U', 4, 1, ramp(n, 1000.0)},
              {"x", F, coordinate_size},
              {"normal", F, 4, 3, ramp(3 * n, 0.25)},
              {"ring", 'U', 2, 1, ramp(n, 1.0)},
              {"label", 'I', 1, 1, ramp(n, 0.0)},
              {"time", F, 8, 1, ramp(n, 0.001)},
              {"y", F, coordinate_size},
              {"id", 'I', 8, 1, ramp(n, 3.0)}};
  return o;
}

class PcdEncodings : public ::testing::TestWithParam<std::string> {};

TEST_P(PcdEncodings, PlainXyzRoundTrips) {
  const auto pts = sample_points();
  PcdWriteOptions o;
  o.encoding = GetParam();
  const auto r = read_pcd(io::pcd_bytes(pts, o));
  EXPECT_EQ(r.format, "pcd");
  EXPECT_EQ(r.encoding, GetParam());
  EXPECT_EQ(r.dropped, 0u);
  expect_points(r.cloud.points, pts);
}

TEST_P(PcdEncodings, ExtraFieldsPaddingAndFieldOrderF4) {
  const auto pts = sample_points(300);
  const auto r = read_pcd(io::pcd_bytes(pts, rich_fields(pts.size(), GetParam(), 4)));
  expect_points(r.cloud.points, pts);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_P(PcdEncodings, F8CoordinatesKeepDoublePrecision) {
  std::vector<Vec3> pts = sample_points(40);
  for (auto& p : pts) p += Vec3(0.123456789012, 1e-9, 7.000000000001);  // not representable in float
  const auto r = read_pcd(io::pcd_bytes(pts, rich_fields(pts.size(), GetParam(), 8)));
  // Each coordinate within half the local lattice (2^-29 m): float would lose 5e-7 m at 7 m.
  expect_points(r.cloud.points, pts, std::sqrt(3.0) * 0.5 * kLocalLatticeM);
}

TEST_P(PcdEncodings, NanPointsAreDroppedAndCounted) {
  auto pts = sample_points(20);
  pts[3].x() = std::numeric_limits<double>::quiet_NaN();
  pts[7].z() = std::numeric_limits<double>::infinity();
  pts[8].y() = -std::numeric_limits<double>::infinity();
  const auto r = read_pcd(io::pcd_bytes(pts, PcdWriteOptions::with_encoding(GetParam())));
  EXPECT_EQ(r.cloud.points.size(), 17u);
  EXPECT_EQ(r.dropped, 3u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("dropped 3 of 20 points"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.cloud.points[3], pts[4]);
}

TEST_P(PcdEncodings, IntegerCoordinatesRead) {
  const std::vector<Vec3> pts = {{1, 2, 3}, {-4, 5, -6}, {100, 200, 300}};
  PcdWriteOptions o;
  o.encoding = GetParam();
  o.fields = {{"x", 'I', 2}, {"y", 'I', 4}, {"z", 'I', 2}};
  const auto r = read_pcd(io::pcd_bytes(pts, o));
  expect_points(r.cloud.points, pts);
}

INSTANTIATE_TEST_SUITE_P(Pcd, PcdEncodings, ::testing::Values("ascii", "binary", "binary_compressed"),
                         [](const auto& info) { return std::string(info.param); });

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// PCL leaves padding out of ascii lines and compressed blocks; other writers keep it. Both read.
TEST(PcdPadding, AsciiWithoutPaddingTokensReads) {
  const auto pts = sample_points(10);
  PcdWriteOptions o;
  o.encoding = "ascii";
  const std::string plain = io::pcd_bytes(pts, o);
  std::string padded = replace_once(plain, "FIELDS x y z", "FIELDS x _ y z");
  padded = replace_once(padded, "SIZE 4 4 4", "SIZE 4 1 4 4");
  padded = replace_once(padded, "TYPE F F F", "TYPE F U F F");
  padded = replace_once(padded, "COUNT 1 1 1", "COUNT 1 4 1 1");
  expect_points(read_pcd(padded).cloud.points, pts);
}

TEST(PcdPadding, CompressedBlockHoldingThePaddingColumnReads) {
  const auto pts = sample_points(10);
  PcdWriteOptions o;
  o.encoding = "binary_compressed";
  o.fields = {{"x"}, {"pad", 'U', 1, 3, std::vector<double>(30, 0.0)}, {"y"}, {"z"}};
  // Renaming the field keeps its column in the block: the layout of writers that store padding.
  const std::string padded = replace_once(io::pcd_bytes(pts, o), "FIELDS x pad y z", "FIELDS x _ y z");
  expect_points(read_pcd(padded).cloud.points, pts);
}

TEST(PcdLayout, OrganisedCloudWidthTimesHeight) {
  const auto pts = sample_points(12);
  std::string bytes = io::pcd_bytes(pts, PcdWriteOptions::with_encoding("binary"));
  bytes = replace_once(bytes, "WIDTH 12\nHEIGHT 1", "WIDTH 4\nHEIGHT 3");
  expect_points(read_pcd(bytes).cloud.points, pts);
}

TEST(PcdLayout, HeaderCommentsCrlfAndNoPointsLine) {
  const std::string bytes =
      "# .PCD v0.7\r\nVERSION 0.7\r\nFIELDS x y z\r\n# a comment\r\nSIZE 4 4 4\r\nTYPE F F F\r\nWIDTH 2\r\n"
      "HEIGHT 1\r\nDATA ascii\r\n1 2 3\r\n+4 5e1 -6.5\r\n\r\n";
  const auto r = read_pcd(bytes);
  expect_points(r.cloud.points, {{1, 2, 3}, {4, 50, -6.5}});
}

TEST(PcdLayout, PclZeroPaddingAfterCompressedBlockIsIgnored) {
  const auto pts = sample_points(10);
  const std::string bytes = io::pcd_bytes(pts, PcdWriteOptions::with_encoding("binary_compressed")) + std::string(100, '\0');
  const auto r = read_pcd(bytes);
  expect_points(r.cloud.points, pts);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(PcdFile, WritePcdThenReadCloudByPath) {
  const auto dir = test::temp_dir("pcd-file");
  const auto pts = sample_points(100);
  for (const char* enc : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = (dir / (std::string(enc) + ".pcd")).string();
    io::write_pcd(path, pts, rich_fields(pts.size(), enc, 4));
    const auto r = io::read_cloud(path);
    EXPECT_EQ(r.encoding, enc);
    expect_points(r.cloud.points, pts);
  }
}

TEST(PcdWriter, RejectsInconsistentFields) {
  const auto pts = sample_points(3);
  PcdWriteOptions o;
  o.fields = {{"x"}, {"y"}};
  EXPECT_THROW(io::pcd_bytes(pts, o), InputError);
  o.fields = {{"x"}, {"y"}, {"z"}, {"i", 'F', 2, 1, {1, 2, 3}}};
  EXPECT_THROW(io::pcd_bytes(pts, o), InputError);
  o.fields = {{"x"}, {"y"}, {"z"}, {"i", 'F', 4, 1, {1, 2}}};
  EXPECT_THROW(io::pcd_bytes(pts, o), InputError);
  o.fields = {{"x"}, {"y"}, {"z"}};
  o.encoding = "zip";
  EXPECT_THROW(io::pcd_bytes(pts, o), InputError);
}

}  // namespace
}  // namespace fcplan
