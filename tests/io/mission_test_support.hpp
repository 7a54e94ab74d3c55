// Plan folders built by hand for the mission export tests: a ring of viewpoints around the
// synthetic cylinder (scenes::cylinder: radius 1.5 m, axis (0,0,0)-(0,0,16)), flown from a start
// on the ground outside it, with the planned climb and return.
#pragma once

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "fcplan/io/mission/mission.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/trajectory_files.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/trajectory/minco.hpp"
#include "fcplan/trajectory/problem.hpp"
#include "test_support.hpp"

namespace fcplan::test {

struct RingOptions {
  int viewpoints = 8;
  double radius_m = 8.0;   // from the cylinder's axis
  double height_m = 6.0;
  bool return_home = true;  // path ends at the start (planning.return_home)
};

// Start (12,0,0) -> climb to (12,0,h) -> viewpoints around the axis, each looking at the axis at
// 4 m height -> back over (12,0,h) -> start. Every chord stays outside the cylinder's radius.
inline io::PlanFolder ring_plan(const RingOptions& o = {}) {
  const auto scene = scenes::cylinder();
  const double r_cyl = scene.tubes.front().radius_m;
  io::PlanFolder plan;
  const Vec3 start(12, 0, 0), climb(12, 0, o.height_m);
  plan.path.push_back({{start, 0.0, std::numbers::pi}, -1});
  plan.path.push_back({{climb, 0.0, std::numbers::pi}, -1});
  for (int k = 0; k < o.viewpoints; ++k) {
    const double t = 2.0 * std::numbers::pi * k / o.viewpoints;
    const Vec3 p(o.radius_m * std::cos(t), o.radius_m * std::sin(t), o.height_m);
    Pose pose{p, std::atan2(4.0 - o.height_m, o.radius_m - r_cyl), std::atan2(-p.y(), -p.x())};
    plan.viewpoints.push_back({pose, 0});
    plan.path.push_back({pose, k});
  }
  if (o.return_home) {
    plan.path.push_back({{climb, 0.0, std::numbers::pi}, -1});
    plan.path.push_back({{start, 0.0, std::numbers::pi}, -1});
  }
  return plan;
}

// Writes viewpoints.csv and path.csv (and report.json when `report_json` is not empty).
inline void write_plan(const std::filesystem::path& dir, const io::PlanFolder& plan, const std::string& report_json = "") {
  std::filesystem::create_directories(dir);
  io::write_viewpoints_csv((dir / "viewpoints.csv").string(), plan.viewpoints);
  io::write_path_csv((dir / "path.csv").string(), plan.path);
  if (!report_json.empty()) std::ofstream(dir / "report.json") << report_json;
}

// A smooth trajectory through every path row (minimum jerk, at rest at both ends), each piece
// about `speed_mps` on average and a whole number of 0.05 s long (so that 20 Hz setpoints fall on
// the knots). Viewpoints are knots, as the planner's are.
inline Trajectory path_trajectory(const io::PlanFolder& plan, double speed_mps = 1.5) {
  const int n = static_cast<int>(plan.path.size());
  MinimumJerk::Knots knots(n, kTrajectoryDims);
  std::vector<double> yaw;
  for (const auto& w : plan.path) yaw.push_back(w.pose.yaw_rad);
  yaw = unwrap_yaw(yaw);
  for (int i = 0; i < n; ++i) {
    const auto& p = plan.path[i].pose;
    knots.row(i) << p.position.x(), p.position.y(), p.position.z(), p.pitch_rad, yaw[i];
  }
  Eigen::VectorXd durations(n - 1);
  for (int i = 0; i + 1 < n; ++i) {
    const double len = (plan.path[i + 1].pose.position - plan.path[i].pose.position).norm();
    durations[i] = std::max(1.0, 0.05 * std::ceil(len / speed_mps / 0.05));
  }
  MinimumJerk mj;
  mj.solve(knots, durations);
  return mj.trajectory();
}

// The cylinder of ring_plan() as a cloud file (x y z per line), in `dir`.
inline std::filesystem::path write_cylinder_cloud(const std::filesystem::path& dir) {
  const auto path = dir / "cylinder.xyz";
  std::ofstream out(path);
  out.precision(9);
  for (const Vec3& p : scenes::cylinder().points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  return path;
}

// `fcplan plan` of that cylinder into dir/plan (replaced), in sorties whose missions fit 90 s:
// several of them (issue 22). `extra` adds options (--no-view).
inline CliRun plan_cylinder_sorties(const std::filesystem::path& dir, const std::string& extra = "") {
  const auto out = dir / "plan";
  std::filesystem::remove_all(out);
  return run_cli("plan " + write_cylinder_cloud(dir).string() + " --out " + out.string() + " " + extra +
                 " --set scene.start_m=[11.5,0,0] --set scene.has_ground=false"
                 " --set trajectory.max_iterations=40 --set mission.flight_budget_s=90");
}

// A plan folder for the follow mode: the plan files, trajectory_pieces.json, the cylinder's cloud
// and a report.json naming it, with the benchmark's limits; `ground` puts a ground at z = 0.
inline Trajectory write_follow_plan(const std::filesystem::path& dir, const io::PlanFolder& plan, bool ground = false) {
  const Trajectory t = path_trajectory(plan);
  const auto cloud = write_cylinder_cloud(dir);
  const std::string report = std::string(R"({"input": {"cloud": ")") + cloud.string() +
      R"("}, "metrics": {"execution_time_s": )" + std::to_string(t.duration_s()) +
      R"(}, "parameters": {"limits": {"v_max_mps": 2.0, "a_max_mps2": 1.0, "j_max_mps3": 0.5,
      "yaw_rate_max_radps": 1.0, "pitch_rate_max_radps": 1.0}, "camera": {"pitch_min_deg": -85.0,
      "pitch_max_deg": 70.0}, "scene": {"drone_radius_m": 0.3, "map_resolution_m": 0.4, "has_ground": )" +
      (ground ? "true" : "false") + R"(, "ground_z_m": 0.0}}})";
  write_plan(dir, plan, report);
  io::write_trajectory_pieces_json(dir / "trajectory_pieces.json", t);
  return t;
}

struct ExportRun {
  int code = -1;
  std::string err;
};

// `fcplan export ARGS`, its stderr kept in `dir`.
inline ExportRun run_export(const std::string& args, const std::filesystem::path& dir) {
  const auto err = dir / "stderr.txt";
  const std::string cmd = std::string(FCPLAN_CLI) + " export " + args + " 2> " + err.string() + " > /dev/null";
  const int status = std::system(cmd.c_str());
  ExportRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

// Zurich, on the ellipsoid near ground level.
inline io::GeoPoint test_origin() { return {47.3977, 8.5456, 488.0}; }

}  // namespace fcplan::test
