// The viewer of a plan of several sorties (issue 22): what the page is given, read back from its
// data block. Every sortie's trajectory on one timeline, at its start_s; the cloud's first-seen
// times from all of them; a bad sorties.json refused by the field's name.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "fcplan/core/camera.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/plan_view.hpp"
#include "fcplan/io/view_html.hpp"
#include "mission_test_support.hpp"
#include "test_support.hpp"
#include "view_test_support.hpp"

namespace fcplan {
namespace {

using json = nlohmann::json;
using test::data_of;
using test::floats;
using test::ints;

std::vector<io::ViewData::Sample> line(double t0, double x0, double x1, int n) {
  std::vector<io::ViewData::Sample> out;
  for (int i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    out.push_back({t0 + 10.0 * f, {Vec3(x0 + (x1 - x0) * f, 0.0, 5.0), 0.0, 0.0}, 1.0});
  }
  return out;
}

TEST(ViewSorties, EachSortieOnTheMissionTimeline) {
  io::ViewData d;
  d.points = {Vec3(0, 0, 0)};
  d.sorties.push_back({1, 1, 0.0, 10.0, line(0.0, 0.0, 10.0, 3)});
  d.sorties.push_back({2, 2, 4.5, 10.0, line(4.5, 20.0, 30.0, 4)});
  const json j = data_of(io::view_html(d));
  ASSERT_TRUE(j.contains("sorties"));
  ASSERT_EQ(j["sorties"].size(), 2u);
  EXPECT_TRUE(floats(j["trajectory"]["t_s"]).empty());  // no whole-plan trajectory
  const json& b = j["sorties"][1];
  EXPECT_EQ(b["id"], 2);
  EXPECT_EQ(b["drone"], 2);
  EXPECT_DOUBLE_EQ(b["start_s"].get<double>(), 4.5);
  EXPECT_DOUBLE_EQ(b["duration_s"].get<double>(), 10.0);
  const auto t = floats(b["trajectory"]["t_s"]);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_FLOAT_EQ(t.front(), 4.5f);  // placed at its take-off: it flies with sortie 1
  EXPECT_FLOAT_EQ(t.back(), 14.5f);
  EXPECT_FLOAT_EQ(floats(b["trajectory"]["positions"])[0], 20.0f);
  EXPECT_FALSE(data_of(io::view_html(io::ViewData{})).contains("sorties"));  // a single flight: none
}

TEST(ViewSorties, BadSortieDataIsNamed) {
  auto expect_error = [](const io::ViewData& d, const std::string& field) {
    try {
      io::view_html(d);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  io::ViewData d;
  d.sorties.push_back({1, 1, 0.0, 10.0, line(0.0, 0.0, 10.0, 3)});
  d.sorties.push_back({2, 1, 30.0, 10.0, line(30.0, 0.0, 10.0, 3)});
  io::ViewData bad = d;
  bad.sorties[1].trajectory[2].t_s = 0.0;
  expect_error(bad, "sortie 2 trajectory times");
  bad = d;
  bad.sorties[0].start_s = -1.0;
  expect_error(bad, "sortie 1: start_s");
  bad = d;
  bad.trajectory = line(0.0, 0.0, 1.0, 2);
  expect_error(bad, "no whole-plan trajectory");
}

// A plan folder of two sorties by hand: a wall of points at x = 0, and the same 10 s pass in front
// of it flown by sortie 1 from 0 s and by sortie 2 from 100 s (photos in sortie 2 only).
struct SortieFolder {
  std::filesystem::path dir;
  std::vector<Vec3> wall;
};

SortieFolder write_sortie_folder(const std::string& name) {
  SortieFolder f;
  f.dir = test::temp_dir(name);
  std::filesystem::remove_all(f.dir / "sorties");
  std::ofstream cloud(f.dir / "wall.xyz");
  for (int y = -20; y <= 20; ++y)
    for (int z = -10; z <= 10; ++z) {
      f.wall.emplace_back(0.0, 0.1 * y, 0.1 * z);
      cloud << 0.0 << " " << 0.1 * y << " " << 0.1 * z << "\n";
    }
  cloud.close();
  std::ofstream(f.dir / "report.json") << json{{"input", {{"cloud", (f.dir / "wall.xyz").string()}}}}.dump();
  std::vector<io::TrajectorySample> pass;
  for (int i = 0; i <= 20; ++i) {
    io::TrajectorySample s;
    s.t_s = 0.5 * i;
    s.pose.position = Vec3(6.0, -2.0 + 0.2 * i, 0.0);
    look_at(s.pose.position, Vec3(0.0, s.pose.position.y(), 0.0), s.pose.pitch_rad, s.pose.yaw_rad);
    s.velocity_mps = Vec3(0.0, 0.4, 0.0);
    pass.push_back(s);
  }
  for (const char* nn : {"01", "02"}) {
    std::filesystem::create_directories(f.dir / "sorties" / nn);
    io::write_trajectory_csv((f.dir / "sorties" / nn / "trajectory.csv").string(), pass);
  }
  io::write_photos_csv((f.dir / "sorties" / "02" / "photos.csv").string(), {{2.0, pass[4].pose, -1}, {3.0, pass[6].pose, -1}});
  const json sorties = {{"sorties", {{{"id", 1}, {"drone", 1}, {"start_s", 0.0}, {"duration_s", 10.0}},
                                     {{"id", 2}, {"drone", 1}, {"start_s", 100.0}, {"duration_s", 10.0}}}},
                        {"makespan_s", 110.0}};
  std::ofstream(f.dir / "sorties.json") << sorties.dump();
  return f;
}

TEST(ViewSorties, ReadsEverySortieOfAPlanFolder) {
  const SortieFolder f = write_sortie_folder("view-sorties");
  const io::PlanFolderView v = io::read_plan_view(f.dir, "", PlannerConfig{});
  const io::ViewData& d = v.data;
  EXPECT_TRUE(d.trajectory.empty());
  ASSERT_EQ(d.sorties.size(), 2u);
  EXPECT_EQ(d.sorties[1].id, 2);
  EXPECT_DOUBLE_EQ(d.sorties[1].start_s, 100.0);
  ASSERT_EQ(d.sorties[1].trajectory.size(), 21u);
  EXPECT_NEAR(d.sorties[0].trajectory.front().t_s, 0.0, 1e-9);
  EXPECT_NEAR(d.sorties[1].trajectory.front().t_s, 100.0, 1e-9);  // its own t = 0 at its take-off
  EXPECT_NEAR(d.sorties[1].trajectory.back().t_s, 110.0, 1e-9);
  ASSERT_EQ(d.photos.size(), 2u);  // sortie 2's photos, on the mission's timeline
  EXPECT_NEAR(d.photos[0].t_s, 102.0, 1e-6);
  EXPECT_NEAR(d.photos[1].t_s, 103.0, 1e-6);
  // Both sorties see the same points; each is first seen during sortie 1, and some are seen.
  ASSERT_EQ(d.first_seen_s.size(), f.wall.size());
  int seen = 0;
  for (double t : d.first_seen_s)
    if (std::isfinite(t)) {
      ++seen;
      EXPECT_LE(t, 10.0 + 1e-6);
    }
  EXPECT_GT(seen, static_cast<int>(f.wall.size()) / 2);
  for (const std::string& note : v.notes) EXPECT_EQ(note.find("trajectory.csv"), std::string::npos) << note;

  // Sortie 2 alone would see them from 100 s on: the earliest over the sorties is kept.
  io::ViewData only2 = d;
  only2.sorties.erase(only2.sorties.begin());
  only2.first_seen_s.clear();
  io::add_visibility(only2, PlannerConfig{});
  for (double t : only2.first_seen_s) {
    if (std::isfinite(t)) {
      EXPECT_GE(t, 100.0 - 1e-6);
    }
  }

  const json j = data_of(io::view_html(d));
  ASSERT_EQ(j["sorties"].size(), 2u);
  EXPECT_FLOAT_EQ(floats(j["sorties"][1]["trajectory"]["t_s"]).front(), 100.0f);
}

TEST(ViewSorties, ABadSortiesJsonIsRefusedByItsField) {
  const SortieFolder f = write_sortie_folder("view-sorties-bad");
  const auto expect_error = [&](const json& sorties, const std::string& field) {
    std::ofstream(f.dir / "sorties.json") << sorties.dump();
    try {
      io::read_plan_view(f.dir, "", PlannerConfig{});
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("sorties.json"), std::string::npos) << e.what();
    }
  };
  const json good = {{"id", 1}, {"drone", 1}, {"start_s", 0.0}, {"duration_s", 10.0}};
  json late = good;
  late["start_s"] = "soon";
  expect_error({{"sorties", {good, late}}}, "sorties[1].start_s");
  json no_drone = good;
  no_drone.erase("drone");
  expect_error({{"sorties", {no_drone}}}, "sorties[0].drone");
  json zero = good;
  zero["id"] = 0;
  expect_error({{"sorties", {zero}}}, "sorties[0].id");
  expect_error({{"flights", json::array()}}, "\"sorties\"");
  json third = good;
  third["id"] = 3;  // no sorties/03
  expect_error({{"sorties", {third}}}, "sorties/03/trajectory.csv");
}

// `fcplan plan` of a plan of sorties writes a view.html with every sortie; `fcplan view` rebuilds
// the same from the folder. Both read back against sorties.json.
TEST(ViewSorties, PlanAndViewShowEverySortie) {
  const auto dir = test::temp_dir("view-sorties-cli");
  const auto out = dir / "plan";
  const auto planned = test::plan_cylinder_sorties(dir);
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  std::ifstream in(out / "sorties.json");
  const json sj = json::parse(in);
  const std::size_t n = sj["sorties"].size();
  ASSERT_GE(n, 2u);
  const auto check = [&](const std::filesystem::path& page) {
    std::ifstream h(page);
    std::stringstream s;
    s << h.rdbuf();
    const json j = data_of(s.str());
    ASSERT_EQ(j["sorties"].size(), n) << page;
    EXPECT_TRUE(floats(j["trajectory"]["t_s"]).empty()) << page;
    for (std::size_t k = 0; k < n; ++k) {
      const json& a = j["sorties"][k];
      const json& b = sj["sorties"][k];
      EXPECT_EQ(a["id"], b["id"]);
      EXPECT_EQ(a["drone"], b["drone"]);
      EXPECT_NEAR(a["start_s"].get<double>(), b["start_s"].get<double>(), 1e-9);
      EXPECT_NEAR(a["duration_s"].get<double>(), b["duration_s"].get<double>(), 1e-9);
      const auto t = floats(a["trajectory"]["t_s"]);
      ASSERT_GE(t.size(), 2u);
      EXPECT_NEAR(t.front(), b["start_s"].get<double>(), 1e-3) << page;
      EXPECT_NEAR(t.back(), b["start_s"].get<double>() + b["duration_s"].get<double>(), 0.05) << page;
    }
    EXPECT_TRUE(j["cloud"].contains("first_seen_s")) << page;
  };
  check(out / "view.html");
  const auto viewed = test::run_cli("view " + out.string() + " --out " + (dir / "rebuilt.html").string());
  ASSERT_EQ(viewed.exit_code, 0) << viewed.output;
  check(dir / "rebuilt.html");
}

}  // namespace
}  // namespace fcplan
