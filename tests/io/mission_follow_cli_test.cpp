// `fcplan export` in follow mode end to end: the plan folder with its trajectory and cloud in,
// missions, setpoints.csv and mission_check.json out, read back.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcplan/io/mission/qgc_plan.hpp"
#include "mission_test_support.hpp"
#include "qgc_plan_validator.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_export;
const std::string kOrigin = " --origin 47.3977,8.5456,488";
const auto kGeo = io::Georeference::local_tangent(test::test_origin(), 90.0);

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

double param(const json& item, int i) {
  const auto& v = item["params"][i];
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

int count(const json& plan, int command) {
  int n = 0;
  for (const auto& it : plan["mission"]["items"]) n += it["command"] == command;
  return n;
}

// Columns of setpoints.csv by name, one vector per row.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const {
    const auto k = std::find(names.begin(), names.end(), name) - names.begin();
    return rows[row][static_cast<std::size_t>(k)];
  }
};
Csv read_csv(const fs::path& p) {
  std::ifstream in(p);
  Csv c;
  std::string line, cell;
  std::getline(in, line);
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) c.names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> row;
    while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
    EXPECT_EQ(row.size(), c.names.size());
    c.rows.push_back(row);
  }
  return c;
}

TEST(MissionFollowCli, DefaultFliesTheTrajectoryWithItsChecksAndEstimate) {
  const auto dir = test::temp_dir("cli-follow");
  test::write_follow_plan(dir, test::ring_plan());
  const auto r = run_export(dir.string() + kOrigin + " --format all", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"mission.plan", "mission.kmz", "mission.kml", "mission_check.json", "setpoints.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const json plan = read_json(dir / "mission.plan");
  EXPECT_TRUE(test::validate_qgc_plan(plan).empty());
  EXPECT_EQ(count(plan, io::mav::IMAGE_START_CAPTURE), 8);
  const json check = read_json(dir / "mission_check.json");
  EXPECT_EQ(check["mode"], "trajectory");
  EXPECT_EQ(check["photos_from"], "viewpoints");
  EXPECT_EQ(check["photos"], 8);
  EXPECT_TRUE(check["follow"]["clearance_checked"].get<bool>());
  EXPECT_GE(check["follow"]["min_leg_clearance_m"].get<double>(), 0.3);
  EXPECT_LE(check["follow"]["max_deviation_m"].get<double>(), 0.2);
  for (const auto& e : check["exports"]) {
    EXPECT_GT(e["estimated_flight_s"].get<double>(), e["estimated_flight_without_takeoff_landing_s"].get<double>());
    EXPECT_TRUE(e["warnings"].empty()) << e["format"] << ": " << e["warnings"].dump();
  }
  EXPECT_NE(r.err.find("estimated flight"), std::string::npos) << r.err;
  // `fcplan view` shows the estimates beside the trajectory's flight time.
  ASSERT_EQ(std::system((test::cli() + " -q view " + dir.string() + " --cloud " + (dir / "cylinder.xyz").string()).c_str()), 0);
  std::ifstream view_in(dir / "view.html");
  std::stringstream view;
  view << view_in.rdbuf();
  EXPECT_NE(view.str().find("\"mission\":{\"exports\":[{\"estimated_flight_s\":"), std::string::npos);
  // The stop-and-go path of the same plan when asked for; the summary starts afresh for it.
  ASSERT_EQ(run_export(dir.string() + kOrigin + " --format qgc --follow path", dir).code, 0);
  const json path_check = read_json(dir / "mission_check.json");
  EXPECT_EQ(path_check["mode"], "path");
  EXPECT_EQ(path_check["exports"].size(), 1u);
  EXPECT_GT(path_check["exports"][0]["estimated_flight_s"].get<double>(),
            check["exports"][0]["estimated_flight_s"].get<double>());
}

// Issue 26, item 5: a derived start floats 1.5 m above the ground; home is the ground below it,
// the takeoff climbs to the start, and every height is above that ground.
TEST(MissionFollowCli, HomeIsTheGroundBelowADerivedStart) {
  auto ring = test::ring_plan();
  ring.path.front().pose.position.z() = 1.5;
  ring.path.back().pose.position.z() = 1.5;
  for (const char* mode : {"trajectory", "path"}) {
    const auto dir = test::temp_dir(std::string("cli-ground-") + mode);
    test::write_follow_plan(dir, ring, /*ground=*/true);
    const auto r = run_export(dir.string() + kOrigin + " --format qgc --follow " + mode, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const json plan = read_json(dir / "mission.plan");
    const auto& home = plan["mission"]["plannedHomePosition"];
    const io::GeoPoint home_geo{home[0].get<double>(), home[1].get<double>(), home[2].get<double>()};
    EXPECT_LT((kGeo.to_local(home_geo) - Vec3(12, 0, 0)).norm(), 0.01) << mode;
    const auto& items = plan["mission"]["items"];
    ASSERT_EQ(items.front()["command"], io::mav::NAV_TAKEOFF);
    EXPECT_NEAR(param(items.front(), 6), 1.5, 0.01) << "the takeoff climbs to the start";
    // Every waypoint's height is its z above the ground (the viewpoints at z = 6: 6 m, not 4.5).
    int at_six = 0;
    for (const auto& it : items) {
      if (it["command"] != io::mav::NAV_WAYPOINT) continue;
      const Vec3 p = kGeo.to_local({param(it, 4), param(it, 5), home_geo.height_m + param(it, 6)});
      EXPECT_NEAR(param(it, 6), p.z(), 0.01);
      at_six += std::abs(param(it, 6) - 6.0) < 0.01;
    }
    EXPECT_GE(at_six, 8) << mode;
    EXPECT_EQ(items.back()["command"], io::mav::NAV_LAND);
    EXPECT_EQ(read_json(dir / "mission_check.json")["home"]["from"], "the ground below the start");
  }
}

// setpoints.csv agrees with trajectory_pieces.json at the knots (the pieces last whole 0.05 s), its
// velocity is the derivative of its position, and its NED columns are the plan frame seen from home.
TEST(MissionFollowCli, SetpointsAreThePiecesAt20Hz) {
  const auto dir = test::temp_dir("cli-setpoints");
  test::write_follow_plan(dir, test::ring_plan());
  ASSERT_EQ(run_export(dir.string() + kOrigin + " --format kml", dir).code, 0);
  const Csv sp = read_csv(dir / "setpoints.csv");
  for (const char* c : {"t", "x", "vx", "ax", "yaw", "yaw_rate", "pitch", "north", "east", "down", "vn", "heading"})
    EXPECT_NE(std::find(sp.names.begin(), sp.names.end(), c), sp.names.end()) << c;
  const json pieces = read_json(dir / "trajectory_pieces.json");
  const double dt = 0.05;
  ASSERT_NEAR(sp.rows.size(), std::floor(pieces["duration_s"].get<double>() / dt + 1e-9) + 1, 1.0);
  double t = 0.0;
  int knots = 0;
  for (const auto& piece : pieces["pieces"]) {
    const auto row = static_cast<std::size_t>(std::llround(t / dt));
    ASSERT_LT(row, sp.rows.size());
    ASSERT_NEAR(sp.at(row, "t"), t, 1e-6);
    for (const auto& [dim, pos, vel] : {std::tuple{"x", "x", "vx"}, {"y", "y", "vy"}, {"z", "z", "vz"}}) {
      EXPECT_NEAR(sp.at(row, pos), piece[dim][0].get<double>(), 1e-4) << "knot at t = " << t;
      EXPECT_NEAR(sp.at(row, vel), piece[dim][1].get<double>(), 1e-4) << "knot at t = " << t;
    }
    EXPECT_NEAR(sp.at(row, "yaw"), piece["yaw"][0].get<double>(), 1e-5);
    EXPECT_NEAR(sp.at(row, "pitch"), piece["pitch"][0].get<double>(), 1e-5);
    t += piece["duration_s"].get<double>();
    ++knots;
  }
  EXPECT_EQ(knots, static_cast<int>(test::ring_plan().path.size()) - 1);
  // Central differences: jerk here stays below 2 m/s^3, so the error is below 2 dt^2 / 6 plus rounding.
  for (std::size_t k = 1; k + 1 < sp.rows.size(); ++k)
    for (const auto& [pos, vel] : {std::pair{"x", "vx"}, {"y", "vy"}, {"z", "vz"}, {"north", "vn"}, {"down", "vd"}}) {
      const double d = (sp.at(k + 1, pos) - sp.at(k - 1, pos)) / (2 * dt);
      EXPECT_NEAR(d, sp.at(k, vel), 0.003) << pos << " at row " << k;
    }
  // NED at home (the start, (12, 0, 0) in the east-north-up plan frame): north = y, east = x - 12,
  // down = -z, to the Earth's curvature over 20 m (millimetres); heading = 90 deg - yaw.
  const json check = read_json(dir / "mission_check.json");
  const io::NedFrame ned({check["home"]["lat_deg"].get<double>(), check["home"]["lon_deg"].get<double>(),
                          check["home"]["height_m"].get<double>()});
  for (std::size_t k = 0; k < sp.rows.size(); k += 37) {
    const Vec3 p(sp.at(k, "x"), sp.at(k, "y"), sp.at(k, "z"));
    const Vec3 n = ned.ned(kGeo.to_geodetic(p));
    EXPECT_NEAR(sp.at(k, "north"), n.x(), 1e-3);
    EXPECT_NEAR(sp.at(k, "east"), n.y(), 1e-3);
    EXPECT_NEAR(sp.at(k, "down"), n.z(), 1e-3);
    EXPECT_NEAR(sp.at(k, "north"), p.y(), 0.01);
    EXPECT_NEAR(sp.at(k, "east"), p.x() - 12.0, 0.01);
    EXPECT_NEAR(sp.at(k, "vn"), sp.at(k, "vy"), 1e-3);
    EXPECT_NEAR(sp.at(k, "ve"), sp.at(k, "vx"), 1e-3);
    EXPECT_NEAR(std::remainder(sp.at(k, "heading") - (std::numbers::pi / 2 - sp.at(k, "yaw")), 2 * std::numbers::pi), 0.0, 1e-4);
    EXPECT_NEAR(sp.at(k, "heading_rate"), -sp.at(k, "yaw_rate"), 1e-9);
  }
}

// The photos a QGC plan takes, read back: a single capture at the waypoint before it, and after
// it a camera run (IMAGE_START_CAPTURE with a count) of photos one interval apart.
struct ReadBackPhoto {
  Vec3 waypoint;           // where the photo (or the run's first photo before it) is taken
  int in_run = 0;          // 0: at the waypoint; i: the i-th photo of the run after it
  double interval_s = 0.0;
};
std::vector<ReadBackPhoto> qgc_photos(const json& plan) {
  std::vector<ReadBackPhoto> out;
  Vec3 at = Vec3::Zero();
  const double home_h = plan["mission"]["plannedHomePosition"][2].get<double>();
  for (const auto& it : plan["mission"]["items"]) {
    if (it["command"] == io::mav::NAV_WAYPOINT) at = kGeo.to_local({param(it, 4), param(it, 5), home_h + param(it, 6)});
    if (it["command"] != io::mav::IMAGE_START_CAPTURE) continue;
    if (param(it, 2) == 1) {
      out.push_back({at, 0, 0.0});
      continue;
    }
    EXPECT_EQ(param(it, 3), 0);  // no sequence number for a run
    for (int i = 1; i <= static_cast<int>(param(it, 2)); ++i) out.push_back({at, i, param(it, 1)});
  }
  return out;
}

// With photos.csv (the photo schedule), a photo is taken at each of its rows, one for one: at its
// waypoint, or, for rows at even instants between two of them, by a camera run.
TEST(MissionFollowCli, PhotosCsvGivesThePhotos) {
  const auto dir = test::temp_dir("cli-photos");
  const Trajectory t = test::write_follow_plan(dir, test::ring_plan());
  std::vector<io::PhotoRow> rows;
  for (double time = 5.0; time < t.duration_s() - 2.0; time += 3.1) {
    const auto s = t.sample(time);
    rows.push_back({time, Pose{s.position, s.pitch_rad, s.yaw_rad}, -1});
  }
  ASSERT_GE(rows.size(), 5u);
  // Row 3 off the even instants: it and its neighbours take their photos at waypoints.
  rows[3].t_s += 0.5;
  const auto moved = t.sample(rows[3].t_s);
  rows[3].pose = Pose{moved.position, moved.pitch_rad, moved.yaw_rad};
  io::write_photos_csv((dir / "photos.csv").string(), rows);
  ASSERT_EQ(run_export(dir.string() + kOrigin + " --format qgc,wpml", dir).code, 0);
  const json check = read_json(dir / "mission_check.json");
  EXPECT_EQ(check["photos_from"], "photos.csv");
  EXPECT_EQ(check["photos"], rows.size());
  for (const auto& e : check["exports"]) EXPECT_EQ(e["photos"], rows.size()) << e["format"];
  const json plan = read_json(dir / "mission.plan");
  const auto photos = qgc_photos(plan);
  ASSERT_EQ(photos.size(), rows.size());
  int runs = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (photos[k].in_run == 0) {
      EXPECT_LT((photos[k].waypoint - rows[k].pose.position).norm(), 0.01) << k;
      continue;
    }
    ++runs;
    // The i-th of the run: i intervals after the row of the waypoint photo that starts it.
    const std::size_t first = k - static_cast<std::size_t>(photos[k].in_run);
    EXPECT_EQ(photos[first].in_run, 0);
    EXPECT_NEAR(rows[k].t_s - rows[first].t_s, photos[k].in_run * photos[k].interval_s, 1e-5) << k;
  }
  // Rows 0 to 4 and the last at waypoints (row 1 alone between 0 and 2 is no run), the rest in a run.
  EXPECT_EQ(runs, static_cast<int>(rows.size()) - 6);
  EXPECT_EQ(photos[1].in_run, 0);
  EXPECT_EQ(photos[5].in_run, 1);
  EXPECT_NEAR(photos[5].interval_s, 3.1, 1e-5);
  // mission_check.json names the run photos and how far the camera's even turns lie from their aim.
  const json& figures = check["follow"]["runs"];
  EXPECT_EQ(figures["photos"].get<int>(), runs);
  EXPECT_GE(figures["pitch_error_deg"]["max"].get<double>(), figures["pitch_error_deg"]["median"].get<double>());
  EXPECT_LE(figures["heading_error_deg"]["max"].get<double>(), 10.0 + 1e-6);  // --aim-tolerance
  // A row off the trajectory means photos.csv is of another plan: refused.
  rows[2].pose.position.x() += 3.0;
  io::write_photos_csv((dir / "photos.csv").string(), rows);
  const auto r = run_export(dir.string() + kOrigin + " --format qgc", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("photos.csv row 4"), std::string::npos) << r.err;
}

TEST(MissionFollowCli, SplitsWhenTheControllerHoldsTooFewItems) {
  const auto dir = test::temp_dir("cli-split");
  test::write_follow_plan(dir, test::ring_plan());
  const auto r = run_export(dir.string() + kOrigin + " --format qgc --max-items 25", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mission.plan"));
  EXPECT_TRUE(fs::exists(dir / "mission-part1.plan"));
  EXPECT_TRUE(fs::exists(dir / "mission-part2.plan"));
  const json check = read_json(dir / "mission_check.json");
  EXPECT_GT(check["exports"][0]["parts"].get<int>(), 1);
  int photos = 0;
  for (int p = 1; p <= check["exports"][0]["parts"].get<int>(); ++p) {
    const json part = read_json(dir / ("mission-part" + std::to_string(p) + ".plan"));
    EXPECT_LE(part["mission"]["items"].size(), 25u);
    photos += count(part, io::mav::IMAGE_START_CAPTURE);
  }
  EXPECT_EQ(photos, 8);
  EXPECT_NE(r.err.find("split"), std::string::npos);
  // Exported again whole, the parts of before go.
  ASSERT_EQ(run_export(dir.string() + kOrigin + " --format qgc", dir).code, 0);
  EXPECT_TRUE(fs::exists(dir / "mission.plan"));
  EXPECT_FALSE(fs::exists(dir / "mission-part1.plan"));
}

TEST(MissionFollowCli, RefusalsNameWhatToGive) {
  const auto dir = test::temp_dir("cli-follow-bad");
  test::write_follow_plan(dir, test::ring_plan());
  // A gimbal that cannot take the planned pitch.
  auto r = run_export(dir.string() + kOrigin + " --format qgc --gimbal-pitch-range -90,-20", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("viewpoint 0"), std::string::npos) << r.err;
  // No cloud for the legs' clearance.
  fs::remove(dir / "cylinder.xyz");
  r = run_export(dir.string() + kOrigin + " --format qgc", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--cloud"), std::string::npos) << r.err;
  test::write_cylinder_cloud(dir / "..");
  EXPECT_EQ(run_export(dir.string() + kOrigin + " --format qgc --cloud " + (dir / ".." / "cylinder.xyz").string(), dir).code, 0);
  // No trajectory and the follow mode asked for.
  fs::remove(dir / "trajectory_pieces.json");
  r = run_export(dir.string() + kOrigin + " --format qgc --follow trajectory", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("trajectory_pieces.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--follow path"), std::string::npos) << r.err;
  r = run_export(dir.string() + kOrigin + " --format qgc --follow sideways", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--follow"), std::string::npos) << r.err;
  r = run_export(dir.string() + kOrigin + " --format qgc --follow-tolerance 0", dir);
  EXPECT_EQ(r.code, 2);
}

}  // namespace
}  // namespace fcplan
