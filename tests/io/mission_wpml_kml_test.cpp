// DJI WPML (KMZ) and KML exports parse back with an XML parser (tinyxml2) and land within 1 cm
// of the plan when converted back to the local frame.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <fstream>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/kml.hpp"
#include "fcplan/io/mission/wpml.hpp"
#include "fcplan/io/zip_archive.hpp"
#include "mission_test_support.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
const auto kGeo = io::Georeference::local_tangent(test::test_origin(), 90.0);

std::string text(const XMLElement* parent, const char* child) {
  const XMLElement* e = parent ? parent->FirstChildElement(child) : nullptr;
  return e && e->GetText() ? e->GetText() : "";
}
double number(const XMLElement* parent, const char* child) { return std::stod(text(parent, child)); }

std::vector<double> split_numbers(const std::string& s, char sep) {
  std::vector<double> out;
  std::stringstream in(s);
  std::string cell;
  while (std::getline(in, cell, sep))
    if (cell.find_first_not_of(" \n\t") != std::string::npos) out.push_back(std::stod(cell));
  return out;
}

// The flight DJI flies: the climb point above home, climb point, viewpoints, climb point, hover.
std::vector<Vec3> expected_flight(const io::PlanFolder& plan) {
  std::vector<Vec3> e{Vec3(12, 0, 2.5), Vec3(12, 0, 6)};
  for (const auto& v : plan.viewpoints) e.push_back(v.pose.position);
  e.push_back(Vec3(12, 0, 6));
  e.push_back(Vec3(12, 0, 2.5));
  return e;
}

struct Kmz {
  XMLDocument template_kml, waylines;
};

void load_kmz(const std::filesystem::path& path, Kmz& kmz) {
  const auto entries = io::read_zip(path);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, "wpmz/template.kml");
  EXPECT_EQ(entries[1].name, "wpmz/waylines.wpml");
  ASSERT_EQ(kmz.template_kml.Parse(entries[0].data.c_str()), tinyxml2::XML_SUCCESS);
  ASSERT_EQ(kmz.waylines.Parse(entries[1].data.c_str()), tinyxml2::XML_SUCCESS);
}

TEST(MissionWpml, KmzParsesBackAndMatchesThePlanWithinOneCentimetre) {
  auto plan = test::ring_plan();
  plan.viewpoints[6].pose.pitch_rad = deg2rad(-100.0);  // below the gimbal: clamped to -90
  io::MissionOptions o;
  o.gimbal_pitch_min_deg = -90.0;
  o.gimbal_pitch_max_deg = 30.0;
  const auto m = io::build_mission(plan, kGeo, o);
  const auto path = test::temp_dir("wpml") / "mission.kmz";
  io::write_kmz(path, io::wpml_files(m, {}));
  Kmz kmz;
  load_kmz(path, kmz);
  for (XMLDocument* d : {&kmz.template_kml, &kmz.waylines}) {
    const XMLElement* root = d->RootElement();
    ASSERT_STREQ(root->Name(), "kml");
    EXPECT_STREQ(root->Attribute("xmlns:wpml"), io::kWpmlNamespace);
    const XMLElement* config = root->FirstChildElement("Document")->FirstChildElement("wpml:missionConfig");
    EXPECT_EQ(text(config, "wpml:finishAction"), "autoLand");
    EXPECT_EQ(text(config, "wpml:executeRCLostAction"), "hover");
  }
  const XMLElement* folder = kmz.waylines.RootElement()->FirstChildElement("Document")->FirstChildElement("Folder");
  EXPECT_EQ(text(folder, "wpml:executeHeightMode"), "relativeToStartPoint");
  const auto expected = expected_flight(plan);
  int index = 0, photos = 0;
  for (const XMLElement* pm = folder->FirstChildElement("Placemark"); pm; pm = pm->NextSiblingElement("Placemark"), ++index) {
    EXPECT_EQ(number(pm, "wpml:index"), index);
    const auto lonlat = split_numbers(text(pm->FirstChildElement("Point"), "coordinates"), ',');
    ASSERT_EQ(lonlat.size(), 2u);
    const Vec3 p = kGeo.to_local({lonlat[1], lonlat[0], m.home.height_m + number(pm, "wpml:executeHeight")});
    ASSERT_LT(static_cast<std::size_t>(index), expected.size());
    EXPECT_LT((p - expected[index]).norm(), 0.01) << "waypoint " << index;
    const XMLElement* group = pm->FirstChildElement("wpml:actionGroup");
    if (index < 2 || index > 9) {
      EXPECT_EQ(group, nullptr);
      continue;
    }
    // A viewpoint: heading to the whole degree, then gimbalRotate and takePhoto on arrival.
    const int k = index - 2;
    const auto& vp = plan.viewpoints[k].pose;
    const double heading = number(pm->FirstChildElement("wpml:waypointHeadingParam"), "wpml:waypointHeadingAngle");
    EXPECT_NEAR(angle_diff(kGeo.yaw_rad(p, heading), vp.yaw_rad), 0.0, deg2rad(0.5 + 1e-6));
    ASSERT_NE(group, nullptr);
    EXPECT_EQ(text(group->FirstChildElement("wpml:actionTrigger"), "wpml:actionTriggerType"), "reachPoint");
    const XMLElement* a0 = group->FirstChildElement("wpml:action");
    const XMLElement* a1 = a0->NextSiblingElement("wpml:action");
    EXPECT_EQ(text(a0, "wpml:actionActuatorFunc"), "gimbalRotate");
    EXPECT_EQ(text(a1, "wpml:actionActuatorFunc"), "takePhoto");
    const double pitch = number(a0->FirstChildElement("wpml:actionActuatorFuncParam"), "wpml:gimbalPitchRotateAngle");
    EXPECT_NEAR(pitch, k == 6 ? -90.0 : rad2deg(vp.pitch_rad), 0.005);
    ++photos;
  }
  EXPECT_EQ(index, static_cast<int>(expected.size()));
  EXPECT_EQ(photos, 8);

  // The template carries the same waypoints with ellipsoidal and relative heights.
  const XMLElement* tfolder = kmz.template_kml.RootElement()->FirstChildElement("Document")->FirstChildElement("Folder");
  EXPECT_EQ(text(tfolder, "wpml:templateType"), "waypoint");
  int t = 0;
  for (const XMLElement* pm = tfolder->FirstChildElement("Placemark"); pm; pm = pm->NextSiblingElement("Placemark"), ++t) {
    const auto lonlat = split_numbers(text(pm->FirstChildElement("Point"), "coordinates"), ',');
    const Vec3 p = kGeo.to_local({lonlat[1], lonlat[0], number(pm, "wpml:ellipsoidHeight")});
    EXPECT_LT((p - expected[t]).norm(), 0.01) << "template waypoint " << t;
    EXPECT_NEAR(number(pm, "wpml:ellipsoidHeight") - m.home.height_m, number(pm, "wpml:height"), 0.002);
  }
  EXPECT_EQ(t, index);
}

TEST(MissionWpml, NoReturnEndsWithoutLanding) {
  test::RingOptions o;
  o.return_home = false;
  const auto files = io::wpml_files(io::build_mission(test::ring_plan(o), kGeo, {}), {});
  XMLDocument d;
  ASSERT_EQ(d.Parse(files.waylines_wpml.c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_EQ(text(d.RootElement()->FirstChildElement("Document")->FirstChildElement("wpml:missionConfig"),
                 "wpml:finishAction"), "noAction");
}

TEST(MissionWpml, DjiHeadingRange) {
  EXPECT_EQ(io::dji_heading_deg(0.0), 0);
  EXPECT_EQ(io::dji_heading_deg(90.0), 90);
  EXPECT_EQ(io::dji_heading_deg(180.0), 180);
  EXPECT_EQ(io::dji_heading_deg(270.0), -90);
  EXPECT_EQ(io::dji_heading_deg(359.6), 0);
  EXPECT_EQ(io::dji_heading_deg(-45.2), -45);
}

TEST(MissionKml, PathAndViewpointsParseBackWithinOneCentimetre) {
  const auto plan = test::ring_plan();
  const auto m = io::build_mission(plan, kGeo, {});
  for (bool absolute : {false, true}) {
    io::KmlOptions o;
    o.absolute = absolute;
    const auto path = test::temp_dir("kml") / "mission.kml";
    io::write_kml(path, io::kml_document(m, o));
    XMLDocument d;
    ASSERT_EQ(d.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS);
    const XMLElement* doc = d.RootElement()->FirstChildElement("Document");
    const XMLElement* line = doc->FirstChildElement("Placemark")->FirstChildElement("LineString");
    EXPECT_EQ(text(line, "altitudeMode"), absolute ? "absolute" : "relativeToGround");
    std::vector<Vec3> back;
    std::stringstream coords(text(line, "coordinates"));
    std::string triple;
    while (coords >> triple) {
      const auto v = split_numbers(triple, ',');
      ASSERT_EQ(v.size(), 3u);
      back.push_back(kGeo.to_local({v[1], v[0], absolute ? v[2] : m.home.height_m + v[2]}));
    }
    auto expected = expected_flight(plan);
    expected.insert(expected.begin(), Vec3(12, 0, 0));  // on the ground at home
    expected.push_back(Vec3(12, 0, 0));                 // landed
    ASSERT_EQ(back.size(), expected.size());
    for (std::size_t i = 0; i < back.size(); ++i) EXPECT_LT((back[i] - expected[i]).norm(), 0.01) << i;
    int viewpoints = 0;
    for (const XMLElement* pm = doc->FirstChildElement("Folder")->FirstChildElement("Placemark"); pm;
         pm = pm->NextSiblingElement("Placemark"), ++viewpoints) {
      EXPECT_EQ(text(pm, "name"), "viewpoint " + std::to_string(viewpoints));
      EXPECT_NE(text(pm, "description").find("heading"), std::string::npos);
      EXPECT_NE(text(pm, "description").find("gimbal pitch"), std::string::npos);
    }
    EXPECT_EQ(viewpoints, 8);
  }
}

TEST(MissionZip, RoundTripsEntriesAndRejectsGarbage) {
  const auto dir = test::temp_dir("zip");
  std::string big(200000, 'x');
  for (std::size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>('a' + i % 26);
  io::write_zip(dir / "a.zip", {{"one.txt", "hello"}, {"dir/two.bin", big}, {"empty", ""}});
  const auto back = io::read_zip(dir / "a.zip");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].data, "hello");
  EXPECT_EQ(back[1].name, "dir/two.bin");
  EXPECT_EQ(back[1].data, big);
  EXPECT_EQ(back[2].data, "");
  std::ofstream(dir / "bad.zip") << "not a zip";
  EXPECT_THROW(io::read_zip(dir / "bad.zip"), InputError);
  EXPECT_THROW(io::write_zip(dir / "no" / "such" / "x.zip", {}), InputError);
}

}  // namespace
}  // namespace fcplan
