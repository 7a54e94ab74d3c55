// Issue 26's targets on the three benchmark scenes with their presets, exported with
// --origin 47.3977,8.5456,488: the missions read back into the plan frame (GeographicLib) keep
// every leg at least the drone radius from the evaluation cloud, take photos.csv's photos one for
// one in follow mode (at waypoints, and by the camera's runs between them) and one at each
// viewpoint in path mode, and in follow mode are estimated at most 1.10 x the trajectory's
// execution time (takeoff and landing excluded) and at least 25 % shorter than the stop-and-go
// path's.
// scripts/bench_export.py makes docs/benchmark.md's table of the same figures.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tinyxml2.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/eval/evaluate.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/mission/georeference.hpp"
#include "fcplan/io/mission/qgc_plan.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/zip_archive.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const io::GeoPoint kOrigin{47.3977, 8.5456, 488.0};
constexpr double kDroneRadius = 0.3;  // BENCHMARK.md

int cli(const std::string& args) {
  const int status = std::system((test::cli() + " -q " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

double param(const json& item, int i) { return item["params"][i].is_null() ? NAN : item["params"][i].get<double>(); }

// A camera run after a waypoint photo: `count` photos (-1: WPML's multipleTiming, which has no
// count and runs to the next photo waypoint), one every `interval_s`.
struct Run {
  int count = 0;
  double interval_s = 0.0;
};

struct Flight {
  std::vector<Vec3> polyline;     // from the takeoff's top, every waypoint, in the plan frame
  std::vector<Vec3> photos;       // where each waypoint photo is taken
  std::vector<std::size_t> legs;  // per waypoint photo: its index in the polyline
  std::vector<Run> runs;          // per waypoint photo: the run it starts
};

// The QGC plan (or its parts) back in the plan frame; a photo at the waypoint before its capture
// (PX4) or, for ArduPilot, the one before the navigation item before it; a capture with a count is
// the run of the photo before it.
Flight read_qgc(const fs::path& dir, bool ardupilot, const io::Georeference& geo) {
  Flight f;
  std::vector<fs::path> files;
  if (fs::exists(dir / "mission.plan")) files.push_back(dir / "mission.plan");
  for (int k = 1; fs::exists(dir / ("mission-part" + std::to_string(k) + ".plan")); ++k)
    files.push_back(dir / ("mission-part" + std::to_string(k) + ".plan"));
  EXPECT_FALSE(files.empty()) << dir;
  std::vector<Vec3> navs;  // every navigation target, the takeoff's top first
  for (const auto& file : files) {
    const json plan = read_json(file);
    const auto& home = plan["mission"]["plannedHomePosition"];
    const double home_h = home[2].get<double>();
    for (const auto& it : plan["mission"]["items"]) {
      const int c = it["command"];
      const auto at = [&] { return geo.to_local({param(it, 4), param(it, 5), home_h + param(it, 6)}); };
      if (c == io::mav::NAV_TAKEOFF) {
        navs.push_back(at());
        f.polyline.push_back(navs.back());
      } else if (c == io::mav::NAV_WAYPOINT) {
        navs.push_back(at());
        if ((f.polyline.back() - navs.back()).norm() > 1e-9) f.polyline.push_back(navs.back());
      } else if (c == io::mav::NAV_LAND) {
        navs.push_back(at());
      } else if (c == io::mav::IMAGE_START_CAPTURE && param(it, 2) != 1) {
        EXPECT_FALSE(f.runs.empty());
        if (!f.runs.empty()) f.runs.back() = {static_cast<int>(param(it, 2)), param(it, 1)};
      } else if (c == io::mav::IMAGE_START_CAPTURE) {
        EXPECT_GE(navs.size(), ardupilot ? 2u : 1u);
        f.photos.push_back(navs[navs.size() - (ardupilot ? 2 : 1)]);
        std::size_t leg = f.polyline.size() - 1;
        while (leg > 0 && (f.polyline[leg] - f.photos.back()).norm() > 1e-9) --leg;
        f.legs.push_back(leg);
        f.runs.emplace_back();
      }
    }
  }
  return f;
}

Flight read_wpml(const fs::path& kmz, double home_h, const io::Georeference& geo) {
  Flight f;
  const auto entries = io::read_zip(kmz);
  tinyxml2::XMLDocument d;
  EXPECT_EQ(d.Parse(entries.at(1).data.c_str()), tinyxml2::XML_SUCCESS);
  const auto* folder = d.RootElement()->FirstChildElement("Document")->FirstChildElement("Folder");
  for (const auto* pm = folder->FirstChildElement("Placemark"); pm; pm = pm->NextSiblingElement("Placemark")) {
    std::stringstream c(pm->FirstChildElement("Point")->FirstChildElement("coordinates")->GetText());
    double lon = 0, lat = 0;
    char comma = 0;
    c >> lon >> comma >> lat;
    const Vec3 p = geo.to_local({lat, lon, home_h + std::stod(pm->FirstChildElement("wpml:executeHeight")->GetText())});
    f.polyline.push_back(p);
    for (const auto* g = pm->FirstChildElement("wpml:actionGroup"); g; g = g->NextSiblingElement("wpml:actionGroup")) {
      const auto* trigger = g->FirstChildElement("wpml:actionTrigger");
      const std::string type = trigger->FirstChildElement("wpml:actionTriggerType")->GetText();
      for (const auto* a = g->FirstChildElement("wpml:action"); a; a = a->NextSiblingElement("wpml:action")) {
        if (std::string(a->FirstChildElement("wpml:actionActuatorFunc")->GetText()) != "takePhoto") continue;
        if (type == "multipleTiming") {
          EXPECT_FALSE(f.runs.empty());
          if (!f.runs.empty()) f.runs.back() = {-1, std::stod(trigger->FirstChildElement("wpml:actionTriggerParam")->GetText())};
          continue;
        }
        EXPECT_EQ(type, "reachPoint");
        f.photos.push_back(p);
        f.legs.push_back(f.polyline.size() - 1);
        f.runs.emplace_back();
      }
    }
  }
  return f;
}

// The smallest distance from p to the polyline's legs [from, to].
double to_legs(const std::vector<Vec3>& polyline, std::size_t from, std::size_t to, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = from; k < to && k + 1 < polyline.size(); ++k) {
    const Vec3 a = polyline[k], d = polyline[k + 1] - a;
    const double u = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * d - p).norm());
  }
  return best;
}

// The flight's photos against photos.csv one for one: each waypoint photo at its row (1 cm); each
// photo of a run at its row's instant (the run's interval after the one before, 10 us: photos.csv's
// six decimals) and within the follow tolerance of the legs it is taken on. Returns the photos.
std::size_t expect_photos_match(const Flight& f, const std::vector<io::PhotoRow>& rows, const std::string& what) {
  constexpr double kTolerance = 0.2 + 0.01;  // --follow-tolerance, and the read-back's centimetre
  std::size_t k = 0, photos = 0;
  for (std::size_t p = 0; p < f.photos.size(); ++p) {
    if (k >= rows.size()) {
      ADD_FAILURE() << what << ": more photos than photos.csv has rows";
      return photos;
    }
    EXPECT_LT((f.photos[p] - rows[k].pose.position).norm(), 0.01) << what << " photo row " << k;
    ++photos;
    const Run& run = f.runs[p];
    int count = run.count;
    if (count < 0) {  // to the next waypoint photo's row
      count = 0;
      while (p + 1 < f.photos.size() && k + count + 1 < rows.size() &&
             (rows[k + count + 1].pose.position - f.photos[p + 1]).norm() > 0.01)
        ++count;
    }
    const std::size_t end = p + 1 < f.legs.size() ? f.legs[p + 1] : f.polyline.size() - 1;
    for (int i = 1; i <= count && k + i < rows.size(); ++i) {
      const io::PhotoRow& r = rows[k + static_cast<std::size_t>(i)];
      EXPECT_NEAR(r.t_s - rows[k].t_s, i * run.interval_s, 1e-5) << what << " row " << k + i;
      EXPECT_LE(to_legs(f.polyline, f.legs[p], end, r.pose.position), kTolerance) << what << " row " << k + i;
      ++photos;
    }
    k += 1 + static_cast<std::size_t>(count);
  }
  EXPECT_EQ(k, rows.size()) << what;
  return photos;
}

void expect_targets(const std::string& scene, const std::string& cloud_file, const std::string& preset) {
  if (!test::require_shared("scenes/" + cloud_file)) return;
  const fs::path dir = test::temp_dir("presets-" + scene), plan = dir / "plan";
  const std::string cloud = (test::shared_dir() / "scenes" / cloud_file).string();
  // The plan's own coverage evaluation is not what is tested here (the missions' clearance and
  // photos are, below): --no-eval saves a quarter of each plan's time.
  ASSERT_EQ(cli("plan " + cloud + " -c " + (test::source_dir() / "configs" / preset).string() + " --out " +
                plan.string() + " --no-view --no-eval"), 0);
  const std::string origin = " --origin 47.3977,8.5456,488 --no-setpoints --cloud " + cloud;
  for (const char* sub : {"ardupilot", "path", "path-wpml"}) fs::create_directories(dir / sub);
  // Follow mode takes photos.csv's photos (the schedule between viewpoints too): at waypoints, and
  // the runs between them by the camera.
  ASSERT_EQ(cli("export " + plan.string() + origin + " --format qgc,wpml"), 0);
  ASSERT_EQ(cli("export " + plan.string() + origin + " --format qgc --autopilot ardupilot --out " +
                (dir / "ardupilot" / "mission.plan").string()), 0);
  ASSERT_EQ(cli("export " + plan.string() + origin + " --format qgc --follow path --out " + (dir / "path" / "mission.plan").string()), 0);
  ASSERT_EQ(cli("export " + plan.string() + origin + " --format wpml --follow path --out " +
                (dir / "path-wpml" / "mission.kmz").string()), 0);

  const auto geo = io::Georeference::local_tangent(kOrigin, 90.0);
  const auto eval_cloud = io::read_cloud(cloud).cloud;  // the evaluation cloud is the input cloud (BENCHMARK.md)
  std::vector<Vec3> points = eval_cloud.points;
  for (Vec3& p : points) p += eval_cloud.offset_m;
  std::vector<Vec3> viewpoints;  // in flight order
  const auto vrows = io::read_viewpoints_csv((plan / "viewpoints.csv").string());
  for (const auto& w : io::read_path_csv((plan / "path.csv").string()))
    if (w.viewpoint >= 0) viewpoints.push_back(vrows[static_cast<std::size_t>(w.viewpoint)].pose.position);

  const auto rows = io::read_photos_csv((plan / "photos.csv").string());
  ASSERT_GT(rows.size(), viewpoints.size());
  const json follow = read_json(plan / "mission_check.json");
  const double home_h = follow["home"]["height_m"].get<double>();
  const std::vector<std::pair<std::string, Flight>> flights = {
      {"follow px4", read_qgc(plan, false, geo)},
      {"follow ardupilot", read_qgc(dir / "ardupilot", true, geo)},
      {"follow wpml", read_wpml(plan / "mission.kmz", home_h, geo)},
      {"path px4", read_qgc(dir / "path", false, geo)},
      {"path wpml", read_wpml(dir / "path-wpml" / "mission.kmz", home_h, geo)}};
  for (const auto& [name, f] : flights) {
    const auto c = eval::clearance(points, f.polyline, 0.02, kDroneRadius);
    ASSERT_TRUE(c.min_m.has_value()) << scene << " " << name;
    EXPECT_GE(*c.min_m, kDroneRadius) << scene << " " << name << ": a leg comes within the drone radius";
    EXPECT_EQ(c.unsafe, 0) << scene << " " << name;
    std::size_t photos = f.photos.size();
    if (name.rfind("follow", 0) == 0) {
      photos = expect_photos_match(f, rows, scene + " " + name);
    } else {
      ASSERT_EQ(f.photos.size(), viewpoints.size()) << scene << " " << name;
      for (std::size_t k = 0; k < viewpoints.size(); ++k)
        EXPECT_LT((f.photos[k] - viewpoints[k]).norm(), 0.01) << scene << " " << name << " photo " << k;
    }
    std::printf("MissionPresets: %s %s: %zu waypoints, legs >= %.2f m from the evaluation cloud, %zu photos (%zu at "
                "waypoints)\n", scene.c_str(), name.c_str(), f.polyline.size(), *c.min_m, photos, f.photos.size());
  }

  const double trajectory = follow["trajectory_execution_time_s"].get<double>();
  const auto estimate = [](const json& check, const std::string& format) {
    for (const auto& e : check["exports"])
      if (e["format"] == format) return e["estimated_flight_without_takeoff_landing_s"].get<double>();
    ADD_FAILURE() << "no " << format << " export";
    return 0.0;
  };
  const std::vector<std::tuple<std::string, double, double>> modes = {
      {"px4", estimate(follow, "qgc"), estimate(read_json(dir / "path" / "mission_check.json"), "qgc")},
      {"ardupilot", estimate(read_json(dir / "ardupilot" / "mission_check.json"), "qgc"),
       estimate(read_json(dir / "path" / "mission_check.json"), "qgc")},
      {"wpml", estimate(follow, "wpml"), estimate(read_json(dir / "path-wpml" / "mission_check.json"), "wpml")}};
  for (const auto& [name, follow_s, path_s] : modes) {
    EXPECT_LE(follow_s, 1.10 * trajectory) << scene << " " << name;
    EXPECT_LE(follow_s, 0.75 * path_s) << scene << " " << name;
    std::printf("MissionPresets: %s %s: trajectory %.1f s, follow %.1f s (%.3f x), path %.1f s (follow %.0f %% shorter)\n",
                scene.c_str(), name.c_str(), trajectory, follow_s, follow_s / trajectory, path_s,
                100.0 * (1.0 - follow_s / path_s));
  }
}

// Issue 26, item 6: a 108 m tower planned as a new user would (no preset: everything derived) exports
// to PX4, the default autopilot, without clamping a photo; with its photos at the viewpoints only
// (--photos viewpoints), in one mission within PX4's 500 items. With photos.csv's whole schedule,
// it is split into missions that continue one another, every photo in them.
TEST(MissionPresets, TallTowerWithTheDefaultsFitsPx4) {
  const fs::path dir = test::temp_dir("presets-tower"), plan = dir / "plan", cloud = dir / "tower.xyz";
  scenes::SceneOptions o;
  o.spacing_m = 0.4;
  o.radius_m = 3.0;
  o.length_m = 72.0;  // a mast 1.5 x as high: 108 m
  {
    std::ofstream out(cloud);
    for (const Vec3& p : scenes::tower(o).points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  ASSERT_EQ(cli("plan " + cloud.string() + " --out " + plan.string() + " --no-view"), 0);
  ASSERT_EQ(cli("export " + plan.string() + " --origin 47.3977,8.5456,488 --no-setpoints --format qgc"), 0);
  const json all = read_json(plan / "mission_check.json")["exports"][0];
  EXPECT_EQ(all["photos"].get<std::size_t>(), io::read_photos_csv((plan / "photos.csv").string()).size());
  EXPECT_GT(all["items"].get<int>(), 500);
  ASSERT_GE(all["parts"].get<int>(), 2);
  for (int k = 1; k <= all["parts"].get<int>(); ++k) {
    const fs::path part = plan / ("mission-part" + std::to_string(k) + ".plan");
    ASSERT_TRUE(fs::exists(part)) << k;
    EXPECT_LE(read_json(part)["mission"]["items"].size(), 500u) << k;
  }
  for (const auto& w : all["warnings"]) EXPECT_NE(w["code"], "gimbal_range") << w["message"];
  // The parts read back take photos.csv's photos one for one, and the flight is the trajectory's pace.
  const auto rows = io::read_photos_csv((plan / "photos.csv").string());
  EXPECT_EQ(expect_photos_match(read_qgc(plan, false, io::Georeference::local_tangent(kOrigin, 90.0)), rows, "tower px4"),
            rows.size());
  const double trajectory_s = read_json(plan / "mission_check.json")["trajectory_execution_time_s"].get<double>();
  EXPECT_LE(all["estimated_flight_without_takeoff_landing_s"].get<double>(), 1.10 * trajectory_s);
  std::printf("MissionPresets: tower 108 m, derived defaults, photos.csv: %d PX4 items in %d parts\n",
              all["items"].get<int>(), all["parts"].get<int>());
  ASSERT_EQ(cli("export " + plan.string() + " --origin 47.3977,8.5456,488 --no-setpoints --format qgc --photos viewpoints"), 0);
  const json check = read_json(plan / "mission_check.json");
  EXPECT_EQ(check["home"]["from"], "the ground below the start");  // the derived start floats above it
  const auto& px4 = check["exports"][0];
  EXPECT_EQ(px4["parts"], 1);
  EXPECT_LE(px4["items"].get<int>(), 500);
  for (const auto& w : px4["warnings"]) EXPECT_NE(w["code"], "gimbal_range") << w["message"];
  EXPECT_TRUE(fs::exists(plan / "mission.plan"));
  std::printf("MissionPresets: tower 108 m, derived defaults: %d PX4 items, %d photos, estimate %.1f s (trajectory %.1f s)\n",
              px4["items"].get<int>(), px4["photos"].get<int>(), px4["estimated_flight_without_takeoff_landing_s"].get<double>(),
              check["trajectory_execution_time_s"].get<double>());
}

TEST(MissionPresets, Pipe) { expect_targets("pipe", "pipe.pcd", "pipe.yaml"); }
TEST(MissionPresets, Christ) { expect_targets("christ", "christ_full.pcd", "christ.yaml"); }
TEST(MissionPresets, Mbs) { expect_targets("mbs", "mbs_full.pcd", "mbs.yaml"); }

}  // namespace
}  // namespace fcplan
