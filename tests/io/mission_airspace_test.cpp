// The export carries the plan's airspace (issue 21, item 3): QGroundControl fence polygons (the
// fence an inclusion, the keep-outs exclusions) read back within 1 cm, KML polygons extruded to their
// heights, and mission_check naming what a format cannot carry.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <fstream>

#include "fcplan/io/mission/checks.hpp"
#include "fcplan/io/mission/kml.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using nlohmann::json;
const auto kGeo = io::Georeference::local_tangent(test::test_origin(), 90.0);

// The ring plan (start (12, 0, 0), viewpoints 8 m from the axis at 6 m) with a report.json whose
// parameters hold an airspace, written and read back as `fcplan export` reads it.
io::PlanFolder plan_with_airspace(const std::string& name) {
  const json report = {
      {"parameters",
       {{"airspace",
         {{"keep_out_boxes_m", {{20, -2, -1, 24, 2, 30}}},
          {"keep_out_prisms", {{{"polygon", {{-20, -20}, {-16, -20}, {-18, -17}, {-20, -20}}}, {"floor_m", 10.0}, {"ceiling_m", 14.0}}}},
          {"fence_m", {{-30, -30}, {30, -30}, {30, 30}, {-30, 30}, {-30, -30}}},
          {"ceiling_m", 40.0}}}}}};
  const auto dir = test::temp_dir(name);
  test::write_plan(dir, test::ring_plan(), report.dump());
  return io::read_plan_folder(dir);
}

TEST(MissionAirspace, QgcFencePolygonsReadBackWithinOneCentimetre) {
  const io::PlanFolder plan = plan_with_airspace("mission-airspace-qgc");
  ASSERT_EQ(plan.airspace.keep_out_boxes_m.size(), 1u);
  ASSERT_EQ(plan.airspace.keep_out_prisms.size(), 1u);
  const io::Mission m = io::build_mission(plan, kGeo, {});
  const auto path = test::temp_dir("mission-airspace-qgc") / "mission.plan";
  io::write_qgc_plan(path, io::qgc_plans(m, {}).front());
  std::ifstream in(path);
  const json j = json::parse(in);
  const auto problems = test::validate_qgc_plan(j);
  EXPECT_TRUE(problems.empty()) << problems.front();
  const json& polygons = j["geoFence"]["polygons"];
  ASSERT_EQ(polygons.size(), 3u);
  const std::vector<std::vector<std::array<double, 2>>> expected{
      {{-30, -30}, {30, -30}, {30, 30}, {-30, 30}}, {{20, -2}, {24, -2}, {24, 2}, {20, 2}}, {{-20, -20}, {-16, -20}, {-18, -17}}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(polygons[i]["inclusion"], i == 0) << i;
    EXPECT_EQ(polygons[i]["version"], 1);
    ASSERT_EQ(polygons[i]["polygon"].size(), expected[i].size()) << i;
    for (std::size_t k = 0; k < expected[i].size(); ++k) {
      const json& v = polygons[i]["polygon"][k];
      const Vec3 back = kGeo.to_local({v[0].get<double>(), v[1].get<double>(), test::test_origin().height_m});
      EXPECT_LT(std::hypot(back.x() - expected[i][k][0], back.y() - expected[i][k][1]), 0.01) << i << " " << k;
    }
  }
  // The ceiling is not in the file; the prism (10-14 m) does not span the flight's heights (0-6 m).
  const io::MissionCheck qgc = io::check_mission(m, {}, "qgc", 10, 500);
  int notes = 0;
  for (const auto& w : qgc.warnings) notes += w.code == "airspace_not_in_file";
  EXPECT_EQ(notes, 2);
  const io::MissionCheck wpml = io::check_mission(m, {}, "wpml", 10, 65536);
  bool wpml_note = false;
  for (const auto& w : wpml.warnings)
    wpml_note = wpml_note || (w.code == "airspace_not_in_file" && w.message.find("no fence field") != std::string::npos);
  EXPECT_TRUE(wpml_note);
  // Without an airspace the fence stays empty and nothing is said.
  const io::Mission plain = io::build_mission(test::ring_plan(), kGeo, {});
  EXPECT_TRUE(io::qgc_plans(plain, {}).front()["geoFence"]["polygons"].empty());
  for (const auto& w : io::check_mission(plain, {}, "wpml", 10, 65536).warnings) EXPECT_NE(w.code, "airspace_not_in_file");
}

TEST(MissionAirspace, KmlPolygonsAreExtrudedToTheirCeilings) {
  const io::Mission m = io::build_mission(plan_with_airspace("mission-airspace-kml"), kGeo, {});
  tinyxml2::XMLDocument d;
  ASSERT_EQ(d.Parse(io::kml_document(m, {}).c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* doc = d.RootElement()->FirstChildElement("Document");
  const tinyxml2::XMLElement* folder = doc->FirstChildElement("Folder");
  ASSERT_NE(folder, nullptr);
  ASSERT_STREQ(folder->FirstChildElement("name")->GetText(), "airspace");
  std::vector<double> ceilings;
  for (const auto* pm = folder->FirstChildElement("Placemark"); pm; pm = pm->NextSiblingElement("Placemark")) {
    const auto* poly = pm->FirstChildElement("Polygon");
    ASSERT_NE(poly, nullptr);
    EXPECT_STREQ(poly->FirstChildElement("extrude")->GetText(), "1");
    const char* coords = poly->FirstChildElement("outerBoundaryIs")->FirstChildElement("LinearRing")->FirstChildElement("coordinates")->GetText();
    std::stringstream s(coords);
    std::string first, t, last;
    s >> first;
    last = first;
    while (s >> t) last = t;
    EXPECT_EQ(first, last) << "a KML ring is closed";
    ceilings.push_back(std::stod(first.substr(first.rfind(',') + 1)));
  }
  ASSERT_EQ(ceilings.size(), 3u);
  EXPECT_NEAR(ceilings[0], 40.0, 1e-3);  // the fence at the ceiling
  EXPECT_NEAR(ceilings[1], 30.0, 1e-3);  // the box's top, above home at z = 0
  EXPECT_NEAR(ceilings[2], 14.0, 1e-3);
}

}  // namespace
}  // namespace fcplan
