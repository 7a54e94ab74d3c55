// `fcplan view DIR`: a plan folder written here by hand, with a camera whose view is known, is turned
// into a view.html whose data the test reads back.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fcplan/core/camera.hpp"
#include "fcplan/geometry/visibility.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/decomposition_file.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

void write_ascii_pcd(const fs::path& p, const std::vector<Vec3>& pts) {
  std::ofstream out(p);
  out << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
  for (const Vec3& v : pts) out << v.x() << " " << v.y() << " " << v.z() << "\n";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json data_block(const std::string& html) {
  const std::string open = "<script id=\"fcplan-data\" type=\"application/json\">";
  const auto start = html.find(open) + open.size();
  return json::parse(html.substr(start, html.find("</script>", start) - start));
}

std::vector<std::uint32_t> words(const json& a) {
  static const std::string abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> bytes;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : a.at("b64").get<std::string>()) {
    if (c == '=') break;
    acc = acc << 6 | static_cast<std::uint32_t>(abc.find(c));
    if ((bits += 6) >= 8) bytes.push_back(static_cast<std::uint8_t>(acc >> (bits -= 8)));
  }
  std::vector<std::uint32_t> w(bytes.size() / 4);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = bytes[4 * i] | bytes[4 * i + 1] << 8 | bytes[4 * i + 2] << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
  return w;
}
std::vector<float> floats(const json& a) {
  std::vector<float> f;
  for (auto w : words(a)) f.push_back(std::bit_cast<float>(w));
  return f;
}

// A cylinder, one viewpoint looking at it from +x, and a trajectory that hovers there for 3 s and then
// at -x: the points the first pose sees are first seen at 0, those only the -x pose sees at 3.
struct Folder {
  fs::path dir;
  std::vector<Vec3> cloud;
  Pose east, west;
};

Folder make_folder(const std::string& name, bool with_cloud_in_report) {
  Folder f;
  f.dir = test::temp_dir(name);
  scenes::SceneOptions o;
  o.length_m = 6.0;
  f.cloud = scenes::cylinder(o).points;
  write_ascii_pcd(f.dir / "cloud.pcd", f.cloud);
  f.cloud = io::read_cloud((f.dir / "cloud.pcd").string()).cloud.points;  // as `fcplan view` reads it
  f.east.position = Vec3(8, 0, 3);
  look_at(f.east.position, Vec3(0, 0, 3), f.east.pitch_rad, f.east.yaw_rad);
  f.west.position = Vec3(-8, 0, 3);
  look_at(f.west.position, Vec3(0, 0, 3), f.west.pitch_rad, f.west.yaw_rad);
  io::write_viewpoints_csv((f.dir / "viewpoints.csv").string(), {{f.east, 0}});
  io::write_path_csv((f.dir / "path.csv").string(), {{f.west, -1}, {f.east, 0}});
  std::vector<io::TrajectorySample> tr;
  for (int k = 0; k <= 5; ++k) tr.push_back({double(k), k < 3 ? f.east : f.west, Vec3(k == 2 ? 1.5 : 0.0, 0, 0)});
  io::write_trajectory_csv((f.dir / "trajectory.csv").string(), tr);
  Skeleton s;
  s.vertices = {Vec3(0, 0, 0), Vec3(0, 0, 6)};
  s.edges = {{0, 1}};
  s.branches = {{0, 1}};
  Decomposition dec;
  dec.subspace_count = 1;
  dec.subspace_of_point.assign(f.cloud.size(), 0);
  io::write_decomposition_json(f.dir / "decomposition.json", s, dec);
  json report = {{"metrics", {{"trajectory_coverage", 55.5}}},
                 {"counts", {{"points", f.cloud.size()}}},
                 {"parameters", {{"camera.max_range_m", 12.0}}}};
  if (with_cloud_in_report) report["input"] = {{"cloud", (f.dir / "cloud.pcd").string()}, {"name", "cylinder"}};
  std::ofstream(f.dir / "report.json") << report.dump();
  return f;
}

TEST(ViewCommand, RebuildsViewHtmlWithFirstSeenTimes) {
  const Folder f = make_folder("viewcmd", true);
  const std::string cmd = test::cli() + " -q view " + f.dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json d = data_block(read_text(f.dir / "view.html"));
  EXPECT_EQ(d["title"], "cylinder");
  EXPECT_DOUBLE_EQ(d["report"]["metrics"]["trajectory_coverage"].get<double>(), 55.5);
  EXPECT_DOUBLE_EQ(d["camera"]["max_range_m"].get<double>(), 12.0);  // the plan's parameters

  // The oracle: the shared visibility model, pose by pose (eval.every_s = 1 takes every sample).
  PlannerConfig config = test::paper_config();
  config.camera.max_range_m = 12.0;
  const Camera camera(config.camera);
  const VoxelGrid occ = occupancy_grid(f.cloud, *config.eval.voxel_m);
  const auto seen = floats(d["cloud"]["first_seen_s"]);
  ASSERT_EQ(seen.size(), f.cloud.size());
  std::size_t at0 = 0, at3 = 0, never = 0;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    const bool e = sees(camera, CameraFrame::of(f.east.pitch_rad, f.east.yaw_rad), f.east.position, occ, f.cloud[i]);
    const bool w = sees(camera, CameraFrame::of(f.west.pitch_rad, f.west.yaw_rad), f.west.position, occ, f.cloud[i]);
    const float expect = e ? 0.0f : w ? 3.0f : std::numeric_limits<float>::infinity();
    EXPECT_EQ(seen[i], expect) << "point " << i;
    at0 += e;
    at3 += !e && w;
    never += !e && !w;
  }
  EXPECT_GT(at0, 0u);
  EXPECT_GT(at3, 0u);
  EXPECT_GT(never, 0u);  // the caps' far sides and the top face away from both poses

  // The viewpoint stands where the first pose stood, so it sees those points; the speed is |v|.
  ASSERT_TRUE(d["viewpoints"].contains("seen_points"));
  EXPECT_EQ(words(d["viewpoints"]["seen_points"]), (std::vector<std::uint32_t>{static_cast<std::uint32_t>(at0)}));
  EXPECT_EQ(floats(d["trajectory"]["speed_mps"])[2], 1.5f);
  EXPECT_EQ(floats(d["skeleton"]["vertices"]).size(), 6u);
}

// unseen.csv: each listed point gets its reason on the page, the rest 255 (seen); a row that names
// a point the cloud does not hold there drops the reasons with a note rather than misplace them.
TEST(ViewCommand, UnseenReasonsFromUnseenCsv) {
  const Folder f = make_folder("viewcmd-unseen", true);
  io::write_unseen_csv((f.dir / "unseen.csv").string(), {{3, f.cloud[3], 4}, {10, f.cloud[10], 2}});
  const std::string cmd = test::cli() + " -q view " + f.dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto why = words(data_block(read_text(f.dir / "view.html"))["cloud"]["unseen_reason"]);
  ASSERT_EQ(why.size(), f.cloud.size());
  for (std::size_t i = 0; i < why.size(); ++i) EXPECT_EQ(why[i], i == 3 ? 4u : i == 10 ? 2u : 255u) << "point " << i;

  io::write_unseen_csv((f.dir / "unseen.csv").string(), {{3, f.cloud[3] + Vec3(0, 0, 1), 4}});
  const test::CliRun r = test::run_cli("view " + f.dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("unseen.csv row 2 names a point that is not the cloud's point 3"), std::string::npos) << r.output;
  EXPECT_FALSE(data_block(read_text(f.dir / "view.html"))["cloud"].contains("unseen_reason"));
}

TEST(ViewCommand, NeedsTheCloud) {
  const Folder f = make_folder("viewcmd2", false);
  const std::string cmd = test::cli() + " -q view " + f.dir.string() + " 2> " + (f.dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_NE(read_text(f.dir / "err.txt").find("--cloud"), std::string::npos);
  // Given with --cloud, it works.
  const std::string with = test::cli() + " -q view " + f.dir.string() + " --cloud " + (f.dir / "cloud.pcd").string() +
                           " -o " + (f.dir / "other.html").string();
  EXPECT_EQ(std::system(with.c_str()), 0);
  EXPECT_TRUE(fs::exists(f.dir / "other.html"));
}

// --recon: the points of a COLMAP model (input frame) become a layer, each with its distance to the cloud.
TEST(ViewCommand, ReconstructionLayerWithDistancesToTheCloud) {
  const Folder f = make_folder("viewcmd-recon", true);
  const fs::path model = f.dir / "model";
  fs::create_directories(model);
  const Vec3 on = f.cloud[7], off = f.cloud[7] + Vec3(0, 0, 40);  // 40 m above one point: the top is nearest
  double off_distance = 1e9;
  for (const Vec3& p : f.cloud) off_distance = std::min(off_distance, (p - off).norm());
  std::ofstream(model / "points3D.txt") << "# COLMAP\n1 " << on.x() << ' ' << on.y() << ' ' << on.z() << " 1 2 3 0.5 1 1 2 2\n"
                                         << "2 " << off.x() << ' ' << off.y() << ' ' << off.z() << " 1 2 3 0.5 1 1 2 2\n";
  const std::string cmd = test::cli() + " -q view " + f.dir.string() + " --recon " + model.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json d = data_block(read_text(f.dir / "view.html"));
  ASSERT_TRUE(d.contains("reconstruction"));
  const auto pos = floats(d["reconstruction"]["positions"]);
  const auto err = floats(d["reconstruction"]["error_m"]);
  ASSERT_EQ(pos.size(), 6u);
  ASSERT_EQ(err.size(), 2u);
  EXPECT_NEAR(err[0], 0.0, 1e-5);
  EXPECT_NEAR(err[1], off_distance, 1e-4);
  // Without --recon, no layer.
  ASSERT_EQ(std::system((test::cli() + " -q view " + f.dir.string()).c_str()), 0);
  EXPECT_FALSE(data_block(read_text(f.dir / "view.html")).contains("reconstruction"));
}

}  // namespace
}  // namespace fcplan
