// The follow mode's mission: the waypoints of mission::follow_trajectory in flight-controller terms.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fcplan/core/angles.hpp"

#include "fcplan/core/error.hpp"
#include "fcplan/io/mission/mission.hpp"
#include "mission_home.hpp"

namespace fcplan::io {
namespace {

// photos.csv must describe this trajectory: each photo on it at its time.
void check_on_trajectory(const PhotoRow& row, std::size_t k, const Trajectory& trajectory) {
  constexpr double kOff = 0.25;  // m; trajectory.csv's rows lie on it to rounding
  const Vec3 at = trajectory.sample(row.t_s).position;
  const double off = (at - row.pose.position).norm();
  if (off <= kOff) return;
  std::ostringstream m;
  m << "photos.csv row " << k + 2 << ": (" << row.pose.position.x() << ", " << row.pose.position.y() << ", "
    << row.pose.position.z() << ") is " << off << " m from where the trajectory is at t = " << row.t_s
    << " s; photos.csv and trajectory_pieces.json are not of one plan (re-plan, or export with --follow path)";
  throw InputError(m.str());
}

// The waypoints the camera is aimed at (the gimbal's pitch, and with `heading` ArduPilot's heading,
// turn evenly from one to the next), marked by `flag`: every photo waypoint, and between two of
// them the fewest waypoints such that the even turns stay within `tolerance_deg` of the planned
// pitch (and heading) of every photo of a camera run (Douglas-Peucker over time, split at the
// waypoint nearest the worst photo). A run's photo between two waypoints that are both aim points
// already keeps what is left (mission::photos_off_the_even_turn gives such photos a waypoint of
// their own).
void mark_aim_points(Mission& m, double tolerance_deg, bool heading, bool MissionWaypoint::*flag) {
  auto& w = m.waypoints;
  const std::size_t n = w.size();
  struct Instant {
    double t_s, pitch_deg, yaw_rad;
  };
  std::vector<Instant> instants;  // the run photos, in time order
  for (const auto& wp : w)
    for (int i = 1; wp.photo >= 0 && i <= wp.run_count; ++i) {
      const mission::Photo& p = m.photos[static_cast<std::size_t>(wp.photo + i)];
      instants.push_back({p.t_s, std::clamp(rad2deg(p.pose.pitch_rad), m.gimbal_pitch_min_deg, m.gimbal_pitch_max_deg),
                          p.pose.yaw_rad});
    }
  const auto split = [&](auto&& self, std::size_t a, std::size_t b) -> void {
    if (b <= a + 1) return;
    const double span = std::max(w[b].t_s - w[a].t_s, 1e-9);
    double worst = 0.0, worst_t = 0.0;
    const auto test = [&](double t, double pitch_deg, double yaw_rad) {
      const double u = (t - w[a].t_s) / span;
      const double pitch = w[a].gimbal_command_deg + u * (w[b].gimbal_command_deg - w[a].gimbal_command_deg);
      const double yaw = w[a].yaw_rad + u * (w[b].yaw_rad - w[a].yaw_rad);  // the planned turn (continuous yaw)
      const double off = std::max(std::abs(pitch_deg - pitch), heading ? std::abs(rad2deg(angle_diff(yaw_rad, yaw))) : 0.0);
      if (off > worst) worst = off, worst_t = t;
    };
    const auto from = std::upper_bound(instants.begin(), instants.end(), w[a].t_s,
                                       [](double t, const Instant& i) { return t < i.t_s; });
    for (auto i = from; i != instants.end() && i->t_s < w[b].t_s; ++i) test(i->t_s, i->pitch_deg, i->yaw_rad);
    if (worst <= tolerance_deg) return;
    std::size_t at = a + 1;
    for (std::size_t k = a + 1; k < b; ++k)
      if (std::abs(w[k].t_s - worst_t) < std::abs(w[at].t_s - worst_t)) at = k;
    w[at].*flag = true;
    self(self, a, at);
    self(self, at, b);
  };
  std::size_t last = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k].photo < 0 && k + 1 < n) continue;
    w[k].*flag = w[k].photo >= 0;
    split(split, last, k);
    last = k;
  }
}

}  // namespace

std::vector<mission::Photo> follow_photos(const PlanFolder& plan, std::string& source, bool viewpoints_only) {
  if (!plan.trajectory)
    throw InputError("the plan folder has no trajectory_pieces.json: following the trajectory needs it; re-plan with "
                     "`fcplan plan`, or export the stop-and-go mission with --follow path");
  std::vector<mission::Photo> out;
  if (plan.photos && !viewpoints_only) {
    source = "photos.csv";
    for (std::size_t k = 0; k < plan.photos->size(); ++k) {
      const PhotoRow& r = (*plan.photos)[k];
      check_on_trajectory(r, k, *plan.trajectory);
      // photos.csv keeps six decimals: a photo at the trajectory's end may read a microsecond past it.
      const double end = plan.trajectory->duration_s();
      const double t = r.t_s > end && r.t_s - end < 1e-5 ? end : r.t_s;
      out.push_back({t, r.pose, r.viewpoint});
    }
    return out;
  }
  source = "viewpoints";
  std::vector<Vec3> positions;
  std::vector<int> rows;
  for (std::size_t r = 0; r < plan.path.size(); ++r) {
    const int v = plan.path[r].viewpoint;
    if (v < 0) continue;
    if (v >= static_cast<int>(plan.viewpoints.size()))
      throw InputError("path.csv row " + std::to_string(r + 1) + ": viewpoint " + std::to_string(v) +
                       " but viewpoints.csv has " + std::to_string(plan.viewpoints.size()) +
                       " rows; the two files are not from the same plan");
    positions.push_back(plan.viewpoints[static_cast<std::size_t>(v)].pose.position);
    rows.push_back(v);
  }
  const std::vector<double> times = mission::viewpoint_pass_times(*plan.trajectory, positions);
  for (std::size_t k = 0; k < rows.size(); ++k)
    out.push_back({times[k], plan.viewpoints[static_cast<std::size_t>(rows[k])].pose, rows[k]});
  return out;
}

Mission build_follow_mission(const PlanFolder& plan, const mission::FollowPath& path,
                             const std::vector<mission::Photo>& photos, const std::string& photos_from,
                             const Georeference& georef, const MissionOptions& o,
                             const mission::PhotoTriggers* triggers) {
  const auto& w = path.waypoints;
  if (w.size() < 2) throw InputError("the trajectory has fewer than two waypoints to fly; check the plan folder");
  Mission m = detail::start_mission(FlightMode::trajectory, w.front().position, w.back().position, georef, o);
  m.photos = photos;
  m.photos_from = photos_from;
  m.photo_hold_s = 0.0;
  m.trajectory_time_s = plan.trajectory ? std::optional<double>(plan.trajectory->duration_s()) : plan.execution_time_s;
  m.follow = {path.tolerance_m, path.max_deviation_m, path.min_leg_clearance_m, path.samples, path.forced_legs,
              path.clearance_checked};
  const detail::WaypointMaker make(m, georef);

  const std::size_t n = w.size();
  // The start at (or right above) home is the takeoff's; the end at home is replaced by the hover
  // above it (the takeoff reversed). A photo there keeps its waypoint.
  const std::size_t first = m.starts_at_home && w.front().photo < 0 ? 1 : 0;
  const bool hover_replaces_end = m.ends_at_home && !m.takeoff_to_start && w.back().photo < 0;
  const std::size_t last = hover_replaces_end ? n - 2 : n - 1;
  std::vector<bool> photographed(plan.viewpoints.size(), false);
  std::vector<int> photo_of, anchor_of(photos.size(), -1);  // the path's photos in `photos`; anchors' slots
  if (triggers) {
    triggers->waypoint_photos(photos, photo_of);
    for (std::size_t a = 0; a < triggers->anchors.size(); ++a) anchor_of.at(static_cast<std::size_t>(triggers->anchors[a])) = static_cast<int>(a);
  }
  for (std::size_t k = first; k <= last; ++k) {
    const auto& f = w[k];
    WaypointRole role = WaypointRole::pass_through;
    if (f.photo >= 0 && !f.aim_only) role = WaypointRole::photo;
    else if (k == 0) role = WaypointRole::start;
    else if (m.ends_at_home && k + 1 == n) role = WaypointRole::home_hover;
    MissionWaypoint mw = make(role, Pose{f.position, f.pitch_rad, f.yaw_rad});
    mw.t_s = f.t_s;
    mw.speed_mps = f.speed_mps;
    mw.corner_radius_m = f.corner_radius_m;
    mw.ball_radius_m = f.ball_radius_m;
    mw.photo = f.photo;
    if (f.photo >= 0 && triggers) {
      mw.photo = photo_of.at(static_cast<std::size_t>(f.photo));
      const int a = anchor_of[static_cast<std::size_t>(mw.photo)];
      if (f.aim_only) {
        mw.photo = -1;
        mw.aim = mw.pitch_aim = true;
      } else {
        mw.run_count = triggers->runs.at(static_cast<std::size_t>(a)).count;
        mw.run_interval_s = triggers->runs.at(static_cast<std::size_t>(a)).interval_s;
      }
    }
    if (mw.photo >= 0) {
      mw.viewpoint = photos[static_cast<std::size_t>(mw.photo)].viewpoint;
      if (mw.viewpoint >= 0 && mw.viewpoint < static_cast<int>(photographed.size())) photographed[mw.viewpoint] = true;
    }
    m.waypoints.push_back(mw);
  }
  if (hover_replaces_end) {
    MissionWaypoint hover = make.hover_above_home(Pose{w.back().position, w.back().pitch_rad, w.back().yaw_rad}, -1);
    hover.t_s = w.back().t_s;
    m.waypoints.push_back(hover);
  }
  m.speed_mps = w[first == 0 ? 0 : first - 1].speed_mps;  // the leg from the takeoff's top
  mark_aim_points(m, kAimToleranceDeg, true, &MissionWaypoint::aim);
  mark_aim_points(m, kAimToleranceDeg, false, &MissionWaypoint::pitch_aim);
  if (photos_from == "viewpoints")
    for (std::size_t v = 0; v < photographed.size(); ++v)
      if (!photographed[v]) m.viewpoints_not_on_path.push_back(static_cast<int>(v));
  return m;
}

}  // namespace fcplan::io
