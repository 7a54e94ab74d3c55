#include <gtest/gtest.h>

#include <fstream>

#include "fcplan/core/error.hpp"
#include "fcplan/io/plan_files.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

void write(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

TEST(PlanFiles, ViewpointsAndPathRoundTrip) {
  const auto d = test::temp_dir("planfiles");
  std::vector<io::ViewpointRow> vps{{{Vec3(1, 2, 3), 0.1, 3.5}, 2}, {{Vec3(-1, 0, 5), -0.4, -1.0}, 0}};
  io::write_viewpoints_csv((d / "v.csv").string(), vps);
  const auto back = io::read_viewpoints_csv((d / "v.csv").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[0].pose.yaw_rad, 3.5 - 2 * M_PI, 1e-6);  // written wrapped to (-pi, pi]
  EXPECT_EQ(back[0].subspace, 2);
  std::vector<Waypoint> path{{{Vec3(0, 0, 0), 0, 0}, -1}, {{Vec3(1, 2, 3), 0.1, 0.2}, 0}};
  io::write_path_csv((d / "p.csv").string(), path);
  const auto pb = io::read_path_csv((d / "p.csv").string());
  ASSERT_EQ(pb.size(), 2u);
  EXPECT_EQ(pb[0].viewpoint, -1);
  EXPECT_EQ(pb[1].pose.position, Vec3(1, 2, 3));
}

TEST(PlanFiles, PhotosRoundTripAndOrder) {
  const auto d = test::temp_dir("planfiles_photos");
  std::vector<io::PhotoRow> photos{{0.0, {Vec3(1, 2, 3), -0.2, 3.5}, 0}, {1.25, {Vec3(2, 2, 3), 0.1, 0.2}, -1}};
  io::write_photos_csv((d / "photos.csv").string(), photos);
  const auto back = io::read_photos_csv((d / "photos.csv").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].t_s, 1.25);
  EXPECT_NEAR(back[0].pose.yaw_rad, 3.5 - 2 * M_PI, 1e-6);
  EXPECT_EQ(back[0].viewpoint, 0);
  EXPECT_EQ(back[1].viewpoint, -1);
  EXPECT_EQ(back[1].pose.position, Vec3(2, 2, 3));
  write(d / "late.csv", "t,x,y,z,pitch,yaw,viewpoint\n2,0,0,0,0,0,-1\n1,0,0,0,0,0,-1\n");
  try {
    io::read_photos_csv((d / "late.csv").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("late.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time order"), std::string::npos) << e.what();
  }
  write(d / "bad.csv", "t,x,y,z,pitch,yaw,viewpoint\n0,0,0,0,0,0,-2\n");
  EXPECT_THROW(io::read_photos_csv((d / "bad.csv").string()), InputError);
}

TEST(PlanFiles, UnseenRoundTripAndBadReasonsAreNamed) {
  const auto d = test::temp_dir("planfiles_unseen");
  io::write_unseen_csv((d / "unseen.csv").string(), {{7, Vec3(500001.5, 4000000.25, -3), 4}, {12, Vec3(0, 0, 0), 0}});
  const auto back = io::read_unseen_csv((d / "unseen.csv").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].point, 7u);
  EXPECT_EQ(back[0].position, Vec3(500001.5, 4000000.25, -3));
  EXPECT_EQ(back[0].reason, 4);
  EXPECT_EQ(back[1].reason, 0);
  write(d / "bad.csv", "point,x,y,z,reason\n3,0,0,0,9\n");
  try {
    io::read_unseen_csv((d / "bad.csv").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"reason\" must be 0 to 5"), std::string::npos) << e.what();
  }
  write(d / "negative.csv", "point,x,y,z,reason\n-1,0,0,0,1\n");
  EXPECT_THROW(io::read_unseen_csv((d / "negative.csv").string()), InputError);
}

TEST(PlanFiles, ColumnsInAnyOrderAndExtraColumns) {
  const auto d = test::temp_dir("planfiles2");
  write(d / "v.csv", "subspace,yaw,pitch,z,y,x,score\n1,0.5,0.25,3,2,1,9\n");
  const auto v = io::read_viewpoints_csv((d / "v.csv").string());
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pose.position, Vec3(1, 2, 3));
  EXPECT_EQ(v[0].subspace, 1);
}

TEST(PlanFiles, MissingColumnIsNamed) {
  const auto d = test::temp_dir("planfiles3");
  write(d / "v.csv", "x,y,z,pitch,subspace\n1,2,3,0,0\n");
  try {
    io::read_viewpoints_csv((d / "v.csv").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("yaw"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("v.csv:1"), std::string::npos);
  }
  write(d / "w.csv", "x,y,z,pitch,yaw,subspace\n1,2,nan,0,0,0\n");
  EXPECT_THROW(io::read_viewpoints_csv((d / "w.csv").string()), InputError);
  write(d / "e.csv", "");
  EXPECT_THROW(io::read_viewpoints_csv((d / "e.csv").string()), InputError);
}

TEST(PlanFiles, ReadsFcPlannerFormat) {
  const auto d = test::temp_dir("planfiles4");
  write(d / "t.txt",
        "TIMESTAMP: 0.000000, X: -0.88, Y: 4.46, Z: -0.59, PITCH: 0.06, YAW: 0.73\n"
        "TIMESTAMP: 0.100000, X: -0.80, Y: 4.40, Z: -0.50, PITCH: 0.07, YAW: 0.74\n");
  const auto t = io::read_any_trajectory((d / "t.txt").string());
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].t_s, 0.1);
  EXPECT_DOUBLE_EQ(t[1].pose.yaw_rad, 0.74);
  write(d / "bad.txt", "TIMESTAMP: 0.0, X: 1, Y: 2, Z: 3, PITCH: 0\n");
  EXPECT_THROW(io::read_fcplanner_trajectory((d / "bad.txt").string()), InputError);
}

}  // namespace
}  // namespace fcplan
