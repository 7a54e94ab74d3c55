#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "fcplan/core/camera.hpp"
#include "fcplan/io/plan_view.hpp"
#include "fcplan/io/view_html.hpp"
#include "test_support.hpp"
#include "view_test_support.hpp"

namespace fcplan {
namespace {

using json = nlohmann::json;
using test::data_of;
using test::floats;
using test::ints;
using test::kOpen;

io::ViewData small_plan() {
  io::ViewData d;
  d.title = "unit";
  d.points = {Vec3(1, 2, 3), Vec3(-1.5, 0.25, 8), Vec3(0, 0, 0)};
  d.point_subspace = {0, 1, -1};
  d.first_seen_s = {0.0, 12.5, std::numeric_limits<double>::infinity()};
  Skeleton s;
  s.vertices = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 2), Vec3(1, 0, 1)};
  s.edges = {{0, 1}, {1, 2}, {1, 3}};
  s.joints = {1};
  s.branches = {{0, 1}, {1, 2}, {1, 3}};
  d.set_skeleton(s);
  d.viewpoints = {{{Vec3(5, 0, 1), -0.2, 3.0}, 0, 17}, {{Vec3(0, 5, 1), 0.1, -1.5}, 1, 4}};
  d.path = {{{Vec3(9, 9, 0), 0, 0}, -1}, {d.viewpoints[0].pose, 0}, {d.viewpoints[1].pose, 1}};
  d.trajectory = {{0.0, {Vec3(9, 9, 0), 0, 0}, 0.0}, {0.5, {Vec3(8, 8, 0), 0, 0.1}, 1.5}};
  d.report = {{"metrics", {{"trajectory_coverage", 66.7}}}, {"counts", {{"points", 3}}}};
  return d;
}

TEST(ViewHtml, ArraysRoundTripThroughBase64) {
  const io::ViewData d = small_plan();
  const json j = data_of(io::view_html(d));
  EXPECT_EQ(j.at("format"), "fcplan-view");
  EXPECT_EQ(j.at("title"), "unit");
  const auto pos = floats(j["cloud"]["positions"]);
  ASSERT_EQ(pos.size(), 9u);
  EXPECT_FLOAT_EQ(pos[3], -1.5f);
  EXPECT_FLOAT_EQ(pos[5], 8.0f);
  EXPECT_EQ(ints(j["cloud"]["subspace"]), (std::vector<int>{0, 1, -1}));
  const auto seen = floats(j["cloud"]["first_seen_s"]);
  EXPECT_FLOAT_EQ(seen[1], 12.5f);
  EXPECT_TRUE(std::isinf(seen[2]) && seen[2] > 0);  // never seen stays +infinity
  EXPECT_EQ(ints(j["skeleton"]["edges"]), (std::vector<int>{0, 1, 1, 2, 1, 3}));
  EXPECT_EQ(ints(j["skeleton"]["joints"]), (std::vector<int>{1}));
  const auto poses = floats(j["viewpoints"]["poses"]);
  ASSERT_EQ(poses.size(), 10u);  // x, y, z, pitch, yaw per viewpoint
  EXPECT_FLOAT_EQ(poses[3], -0.2f);
  EXPECT_FLOAT_EQ(poses[9], -1.5f);
  EXPECT_EQ(ints(j["viewpoints"]["seen_points"]), (std::vector<int>{17, 4}));
  EXPECT_EQ(ints(j["path"]["viewpoint"]), (std::vector<int>{-1, 0, 1}));
  EXPECT_FLOAT_EQ(floats(j["trajectory"]["speed_mps"])[1], 1.5f);
  EXPECT_DOUBLE_EQ(j["report"]["metrics"]["trajectory_coverage"].get<double>(), 66.7);
}

TEST(ViewHtml, PhotosAndThePhotosThatSeeEachPoint) {
  io::ViewData d = small_plan();
  EXPECT_FALSE(data_of(io::view_html(d)).contains("photos"));  // none: no block, no colouring
  EXPECT_FALSE(data_of(io::view_html(d))["cloud"].contains("photo_views"));
  d.photos = {{0.25, {Vec3(9, 9, 0), 0, 0}}, {0.5, {Vec3(8, 8, 1), 0, 0.1}}};
  d.photo_views = {2, 0, 700};
  const json j = data_of(io::view_html(d));
  EXPECT_EQ(floats(j["photos"]["t_s"]), (std::vector<float>{0.25f, 0.5f}));
  EXPECT_EQ(floats(j["photos"]["positions"]), (std::vector<float>{9, 9, 0, 8, 8, 1}));
  EXPECT_EQ(ints(j["cloud"]["photo_views"]), (std::vector<int>{2, 0, 700}));
}

TEST(ViewHtml, WhyEachPointIsUnseen) {
  io::ViewData d = small_plan();
  EXPECT_FALSE(data_of(io::view_html(d))["cloud"].contains("unseen_reason"));  // unknown: no colouring
  d.unseen_reason = {255, 4, 0};
  const json j = data_of(io::view_html(d));
  EXPECT_EQ(ints(j["cloud"]["unseen_reason"]), (std::vector<int>{255, 4, 0}));
  EXPECT_EQ(j["cloud"]["unseen_reason_names"][4], "enclosed");
  EXPECT_EQ(j["cloud"]["unseen_reason_names"].size(), 6u);
  d.unseen_reason = {255, 6, 0};  // 6 is no reason
  EXPECT_THROW(io::view_html(d), InputError);
  d.unseen_reason = {255, 4};  // one short
  EXPECT_THROW(io::view_html(d), InputError);
}

TEST(ViewHtml, AddVisibilityCountsThePhotosThatSeeEachPoint) {
  // A wall in the plane x = 0, facing +x; three photos look at its centre from 6 m, a fourth one
  // from the same place looks away. The wall's centre is seen by exactly three.
  io::ViewData d;
  for (int y = -10; y <= 10; ++y)
    for (int z = -10; z <= 10; ++z) d.points.emplace_back(0.0, 0.1 * y, 0.1 * z);
  const std::size_t centre = 10 * 21 + 10;
  for (const double dy : {-1.0, 0.0, 1.0}) {
    Pose p;
    p.position = Vec3(6.0, dy, 0.0);
    look_at(p.position, Vec3::Zero(), p.pitch_rad, p.yaw_rad);
    d.photos.push_back({static_cast<double>(d.photos.size()), p});
  }
  d.photos.push_back({3.0, {Vec3(6.0, 0.0, 0.0), 0.0, 0.0}});  // yaw 0 looks along +x, away
  io::add_visibility(d, PlannerConfig{});
  ASSERT_EQ(d.photo_views.size(), d.points.size());
  EXPECT_EQ(d.photo_views[centre], 3);
}

TEST(ViewHtml, SkeletonBranchPerVertexAndJoints) {
  const io::ViewData d = small_plan();
  // Vertex 1 is the joint of all three branches: no branch; the others their own.
  EXPECT_EQ(d.vertex_branch, (std::vector<int>{0, -1, 1, 2}));
}

TEST(ViewHtml, TextCannotCloseTheScriptElement) {
  io::ViewData d = small_plan();
  d.title = "a</script><script>alert(1)</script><!-- b";
  d.report["note"] = "</SCRIPT>";
  const std::string html = io::view_html(d);
  const auto start = html.find(kOpen) + std::string(kOpen).size();
  const auto end = html.find("</script>", start);
  const std::string block = html.substr(start, end - start);
  EXPECT_EQ(block.find('<'), std::string::npos);
  const json j = data_of(html);
  EXPECT_EQ(j.at("title"), d.title);  // and it reads back the same
  EXPECT_EQ(j["report"]["note"], "</SCRIPT>");
}

TEST(ViewHtml, InconsistentDataIsNamed) {
  auto expect_error = [](io::ViewData d, const std::string& field) {
    try {
      io::view_html(d);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  io::ViewData d = small_plan();
  d.point_subspace.pop_back();
  expect_error(d, "point_subspace");
  d = small_plan();
  d.first_seen_s[0] = std::nan("");
  expect_error(d, "first_seen_s");
  d = small_plan();
  d.skeleton_edges.push_back({0, 9});
  expect_error(d, "skeleton_edges");
  d = small_plan();
  d.path[1].viewpoint = 5;
  expect_error(d, "path viewpoint");
  d = small_plan();
  d.trajectory[1].t_s = -1.0;
  expect_error(d, "trajectory times");
  d = small_plan();
  d.photo_views = {1, 2};
  expect_error(d, "photo_views");
  d = small_plan();
  d.photos = {{2.0, {}}, {1.0, {}}};
  expect_error(d, "photo times");
}

TEST(ViewHtml, EmptyPlanStillMakesAPage) {
  const json j = data_of(io::view_html(io::ViewData{}));
  EXPECT_TRUE(floats(j["cloud"]["positions"]).empty());
  EXPECT_FALSE(j["cloud"].contains("first_seen_s"));  // unknown, not "never"
  EXPECT_FALSE(j["viewpoints"].contains("seen_points"));
}

TEST(ViewHtml, A75000PointSceneStaysAFewMegabytes) {
  io::ViewData d;
  for (int i = 0; i < 75000; ++i) {
    d.points.push_back(Vec3(std::cos(i * 0.01) * 30.0, std::sin(i * 0.01) * 30.0, i * 0.001));
    d.point_subspace.push_back(i % 7);
    d.first_seen_s.push_back(i * 0.01);
  }
  const std::string html = io::view_html(d);
  // 20 bytes a point as base64 (x 4/3) plus the ~0.6 MB page: 2.6 MB. A JSON list would be ~6 MB.
  EXPECT_LT(html.size(), 3'500'000u);
  EXPECT_GT(html.size(), 2'000'000u);
}

TEST(ViewHtml, WritesTheFile) {
  const auto dir = test::temp_dir("viewhtml");
  io::write_view_html(dir / "view.html", small_plan());
  std::ifstream in(dir / "view.html");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(data_of(s.str()).at("title"), "unit");
  EXPECT_NE(s.str().find("<canvas id=\"view\""), std::string::npos);
}

}  // namespace
}  // namespace fcplan
