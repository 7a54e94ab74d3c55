// The example missions in docs/examples/demo-tower (issue 10: "a mission exported for the demo scene
// is in docs/"): the committed files still load (the QGC plan against the documented schema, the KMZ
// unzips to two XML files, the KML is XML), and exporting the committed plan folder again with the
// documented commands (docs/examples/README.md, scripts/make_examples.sh) gives the same structure:
// the same items, elements, attributes and text, numbers equal up to the last digit printed.
// When the exporter changes on purpose, regenerate the examples with scripts/make_examples.sh.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tinyxml2.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/io/zip_archive.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path example_dir() { return test::source_dir() / "docs" / "examples" / "demo-tower"; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);  // throws (and fails the test) on broken JSON
}

// JSON values equal in structure; numbers within a relative 1e-9 (a libm's last bits), not exactly.
void expect_same_json(const json& a, const json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), 1e-9 * std::max(1.0, std::abs(x))) << where << ": " << x << " vs " << y;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where << " keys";
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << where << "." << it.key() << " missing";
      expect_same_json(it.value(), b[it.key()], where + "." + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where << " length";
    for (std::size_t i = 0; i < a.size(); ++i) expect_same_json(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

// Text equal token by token (split at commas and white space); numeric tokens may differ by one
// unit of the last digit the committed file printed.
void expect_same_text(const std::string& committed, const std::string& fresh, const std::string& where) {
  const auto tokens = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
      if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
        if (!cur.empty()) out.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
  };
  const auto a = tokens(committed), b = tokens(fresh);
  ASSERT_EQ(a.size(), b.size()) << where << ": \"" << committed << "\" vs \"" << fresh << "\"";
  for (std::size_t i = 0; i < a.size(); ++i) {
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double x = std::strtod(a[i].c_str(), &end_a), y = std::strtod(b[i].c_str(), &end_b);
    if (*end_a != '\0' || *end_b != '\0' || a[i].empty()) {
      EXPECT_EQ(a[i], b[i]) << where;
      continue;
    }
    const auto dot = a[i].find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(a[i].size() - dot - 1);
    EXPECT_LE(std::abs(x - y), 1.0001 * std::pow(10.0, -decimals)) << where << ": " << a[i] << " vs " << b[i];
  }
}

void expect_same_xml(const tinyxml2::XMLElement* a, const tinyxml2::XMLElement* b, const std::string& where) {
  ASSERT_NE(a, nullptr) << where;
  ASSERT_NE(b, nullptr) << where << " missing in the fresh export";
  const std::string here = where + "/" + a->Name();
  ASSERT_STREQ(a->Name(), b->Name()) << where;
  for (const auto* attr = a->FirstAttribute(); attr; attr = attr->Next()) {
    const char* other = b->Attribute(attr->Name());
    ASSERT_NE(other, nullptr) << here << " @" << attr->Name();
    expect_same_text(attr->Value(), other, here + " @" + attr->Name());
  }
  expect_same_text(a->GetText() ? a->GetText() : "", b->GetText() ? b->GetText() : "", here);
  const auto* ca = a->FirstChildElement();
  const auto* cb = b->FirstChildElement();
  for (; ca && cb; ca = ca->NextSiblingElement(), cb = cb->NextSiblingElement()) expect_same_xml(ca, cb, here);
  EXPECT_TRUE(!ca && !cb) << here << ": a different number of child elements";
}

void expect_same_xml_text(const std::string& committed, const std::string& fresh, const std::string& name) {
  tinyxml2::XMLDocument a, b;
  ASSERT_EQ(a.Parse(committed.c_str(), committed.size()), tinyxml2::XML_SUCCESS) << "committed " << name << " is not XML";
  ASSERT_EQ(b.Parse(fresh.c_str(), fresh.size()), tinyxml2::XML_SUCCESS) << "fresh " << name << " is not XML";
  expect_same_xml(a.RootElement(), b.RootElement(), name);
}

int run(const std::string& args) {
  const std::string cmd = test::cli() + " -q export " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(MissionExample, CommittedFilesLoad) {
  const fs::path dir = example_dir();
  for (const char* f : {"viewpoints.csv", "path.csv", "report.json", "trajectory_pieces.json", "photos.csv", "mission.plan",
                        "mission.kmz", "mission.kml", "mission_check.json", "setpoints.csv", "ardupilot/mission.plan",
                        "path/mission.plan"})
    ASSERT_TRUE(fs::exists(dir / f)) << "docs/examples/demo-tower/" << f << " is missing (scripts/make_examples.sh)";
  for (const char* f : {"mission.plan", "ardupilot/mission.plan", "path/mission.plan"}) {
    const json plan = read_json(dir / f);
    const auto problems = test::validate_qgc_plan(plan);
    EXPECT_TRUE(problems.empty()) << f << ": " << problems.front();
    EXPECT_GT(plan["mission"]["items"].size(), 10u) << f;
  }
  EXPECT_EQ(read_json(dir / "mission.plan")["mission"]["firmwareType"], 12);  // PX4
  EXPECT_EQ(read_json(dir / "ardupilot/mission.plan")["mission"]["firmwareType"], 3);
  EXPECT_EQ(read_json(dir / "mission_check.json")["mode"], "trajectory");  // the default
  EXPECT_EQ(read_json(dir / "path/mission_check.json")["mode"], "path");

  const auto entries = io::read_zip(dir / "mission.kmz");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, "wpmz/template.kml");
  EXPECT_EQ(entries[1].name, "wpmz/waylines.wpml");
  for (const auto& e : entries) {
    tinyxml2::XMLDocument d;
    EXPECT_EQ(d.Parse(e.data.c_str(), e.data.size()), tinyxml2::XML_SUCCESS) << e.name;
  }
  tinyxml2::XMLDocument kml;
  EXPECT_EQ(kml.LoadFile((dir / "mission.kml").c_str()), tinyxml2::XML_SUCCESS);
  // The demo path returns home: no limit warning says otherwise.
  const json check = read_json(dir / "mission_check.json");
  for (const auto& e : check["exports"])
    for (const auto& w : e["warnings"]) EXPECT_NE(w["code"], "no_return") << e["format"];
}

// The commands of docs/examples/README.md (scripts/make_examples.sh), on a copy of the committed
// plan folder.
TEST(MissionExample, ReExportGivesTheCommittedStructure) {
  const fs::path src = example_dir();
  if (!fs::exists(src / "path.csv")) GTEST_FAIL() << "docs/examples/demo-tower is missing (scripts/make_examples.sh)";
  const fs::path dir = test::temp_dir("mission-example");
  for (const char* f : {"viewpoints.csv", "path.csv", "report.json", "trajectory_pieces.json", "photos.csv"}) fs::copy_file(src / f, dir / f);
  const std::string origin = " --origin 47.3977,8.5456,488";
  ASSERT_EQ(run(dir.string() + origin + " --format all"), 0);
  fs::create_directories(dir / "ardupilot");
  fs::create_directories(dir / "path");
  ASSERT_EQ(run(dir.string() + origin + " --format qgc --autopilot ardupilot --no-setpoints --out " +
                (dir / "ardupilot" / "mission.plan").string()), 0);
  ASSERT_EQ(run(dir.string() + origin + " --format qgc --follow path --no-setpoints --out " +
                (dir / "path" / "mission.plan").string()), 0);

  for (const char* f : {"mission.plan", "mission_check.json", "ardupilot/mission.plan", "ardupilot/mission_check.json",
                        "path/mission.plan", "path/mission_check.json"})
    expect_same_json(read_json(src / f), read_json(dir / f), f);
  expect_same_text(read_text(src / "setpoints.csv"), read_text(dir / "setpoints.csv"), "setpoints.csv");
  expect_same_xml_text(read_text(src / "mission.kml"), read_text(dir / "mission.kml"), "mission.kml");
  const auto committed = io::read_zip(src / "mission.kmz"), fresh = io::read_zip(dir / "mission.kmz");
  ASSERT_EQ(committed.size(), fresh.size());
  for (std::size_t i = 0; i < committed.size(); ++i) {
    EXPECT_EQ(committed[i].name, fresh[i].name);
    expect_same_xml_text(committed[i].data, fresh[i].data, "mission.kmz:" + committed[i].name);
  }
}

}  // namespace
}  // namespace fcplan
