// Waypoint reduction (mission/follow.hpp) on trajectories with known shapes, checked by brute force:
// every trajectory sample within the tolerance of the polyline and every polyline point within it
// of the trajectory; every leg at least the drone radius from every cloud point.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/mission/follow.hpp"
#include "fcplan/trajectory/minco.hpp"

namespace fcplan {
namespace {

using mission::FollowConfig;
using mission::FollowPath;
using mission::LegClearance;
using mission::Photo;

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double to_polyline(const Vec3& p, const FollowPath& f) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < f.waypoints.size(); ++k)
    d = std::min(d, point_segment(p, f.waypoints[k].position, f.waypoints[k + 1].position));
  return d;
}

// A circle of radius r at height h, flown once through knots every 30 degrees, at rest at both ends.
Trajectory circle(double r, double h = 5.0, int knots = 13, double piece_s = 4.0) {
  MinimumJerk::Knots q(knots, kTrajectoryDims);
  for (int i = 0; i < knots; ++i) {
    const double a = 2.0 * std::numbers::pi * i / (knots - 1);
    q.row(i) << r * std::cos(a), r * std::sin(a), h, -0.2, a + std::numbers::pi;
  }
  MinimumJerk mj;
  mj.solve(q, Eigen::VectorXd::Constant(knots - 1, piece_s));
  return mj.trajectory();
}

Trajectory straight(const Vec3& a, const Vec3& b, double duration_s) {
  MinimumJerk::Knots q(2, kTrajectoryDims);
  q.row(0) << a.x(), a.y(), a.z(), 0.0, 0.0;
  q.row(1) << b.x(), b.y(), b.z(), 0.0, 0.0;
  MinimumJerk mj;
  mj.solve(q, Eigen::VectorXd::Constant(1, duration_s));
  return mj.trajectory();
}

void expect_within_tolerance_both_ways(const Trajectory& t, const FollowPath& f, double tol) {
  for (const auto& s : t.sample_every(0.005)) EXPECT_LE(to_polyline(s.position, f), tol + 0.005) << "t = " << s.t_s;
  const auto samples = t.sample_every(0.005);
  for (std::size_t k = 0; k + 1 < f.waypoints.size(); ++k)
    for (int i = 0; i <= 20; ++i) {
      const Vec3 p = f.waypoints[k].position + (f.waypoints[k + 1].position - f.waypoints[k].position) * (i / 20.0);
      double d = std::numeric_limits<double>::infinity();
      for (const auto& s : samples) d = std::min(d, (s.position - p).norm());
      EXPECT_LE(d, tol + 0.005) << "leg " << k;
    }
}

TEST(FollowReduction, StraightFlightNeedsItsTwoEnds) {
  const Trajectory t = straight(Vec3(0, 0, 2), Vec3(30, 0, 2), 20.0);
  const LegClearance free(nullptr, nullptr, 0.3);
  const FollowPath f = mission::follow_trajectory(t, {}, free, FollowConfig{});
  ASSERT_EQ(f.waypoints.size(), 2u);
  EXPECT_LT(f.max_deviation_m, 1e-9);
  EXPECT_EQ(f.waypoints.front().corner_radius_m, 0.0);  // the ends are stops
  // Its one leg cruises at the trajectory's top speed, 1.875 L / T = 2.8125 m/s for a minimum-jerk
  // rest-to-rest piece, to the nearest 0.5 m/s, at most the given maximum.
  EXPECT_NEAR(f.waypoints.front().speed_mps, 3.0, 1e-9);
  FollowConfig capped;
  capped.max_speed_mps = 2.0;
  EXPECT_NEAR(mission::follow_trajectory(t, {}, free, capped).waypoints.front().speed_mps, 2.0, 1e-9);
  EXPECT_FALSE(f.clearance_checked);
}

TEST(FollowReduction, CircleNeedsAboutItsChordCountAndStaysWithinTheTolerance) {
  for (const double tol : {0.1, 0.2, 0.5}) {
    const double r = 8.0;
    const Trajectory t = circle(r);
    const LegClearance free(nullptr, nullptr, 0.3);
    FollowConfig c;
    c.tolerance_m = tol;
    const FollowPath f = mission::follow_trajectory(t, {}, free, c);
    expect_within_tolerance_both_ways(t, f, tol);
    EXPECT_LE(f.max_deviation_m, tol);
    // Chords of a circle with sagitta tol: 2 sqrt(2 r tol - tol^2) long; the minimum-jerk circle is
    // not quite round, so allow a quarter more.
    const double chords = 2.0 * std::numbers::pi * r / (2.0 * std::sqrt(2.0 * r * tol - tol * tol));
    EXPECT_LE(static_cast<double>(f.waypoints.size() - 1), 1.25 * chords + 2) << tol;
    EXPECT_GE(static_cast<double>(f.waypoints.size() - 1), 0.8 * chords) << tol;
    // Times increase, and each waypoint is where the trajectory is at its time.
    for (std::size_t k = 0; k < f.waypoints.size(); ++k) {
      EXPECT_LT((t.sample(f.waypoints[k].t_s).position - f.waypoints[k].position).norm(), 1e-9);
      if (k > 0) {
        EXPECT_GT(f.waypoints[k].t_s, f.waypoints[k - 1].t_s);
      }
    }
  }
}

TEST(FollowReduction, PhotosAreWaypointsAtTheirTimeAndPose) {
  const Trajectory t = circle(8.0);
  std::vector<Photo> photos;
  for (const double time : {3.3, 10.0, 10.01, 27.7, t.duration_s()}) {
    const auto s = t.sample(time);
    photos.push_back({time, Pose{s.position, 0.3, wrap_angle(s.yaw_rad)}, static_cast<int>(photos.size())});
  }
  const LegClearance free(nullptr, nullptr, 0.3);
  const FollowPath f = mission::follow_trajectory(t, photos, free, FollowConfig{});
  int found = 0;
  for (const auto& w : f.waypoints) {
    if (w.photo < 0) continue;
    const auto& p = photos[static_cast<std::size_t>(w.photo)];
    EXPECT_EQ(w.photo, found++);
    EXPECT_NEAR(w.t_s, p.t_s, 1e-12);
    EXPECT_LT((w.position - p.pose.position).norm(), 1e-9);
    EXPECT_NEAR(w.pitch_rad, 0.3, 1e-12);
    EXPECT_NEAR(angle_diff(w.yaw_rad, p.pose.yaw_rad), 0.0, 1e-12);
    EXPECT_NEAR(w.yaw_rad, t.sample(p.t_s).yaw_rad, 1e-9);  // on the trajectory's continuous yaw
    if (w.photo > 0 && w.photo < 4) {
      EXPECT_LE(w.corner_radius_m, 1.0);  // FollowConfig::photo_corner_radius_m
    }
  }
  EXPECT_EQ(found, 5);
  // Out of order is refused.
  std::swap(photos[0], photos[2]);
  EXPECT_THROW(mission::follow_trajectory(t, photos, free, FollowConfig{}), InputError);
}

TEST(FollowReduction, LegsKeepTheDroneRadiusFromTheCloudAndCornersTheirBall) {
  // Posts inside the circle, 1 m from it: a chord cutting a bend towards them by the 0.5 m the
  // tolerance allows would pass within 0.5 m of them; the drone radius is 0.6 m here.
  const double r = 8.0, radius = 0.6;
  const Trajectory t = circle(r);
  std::vector<Vec3> posts;
  for (int k = 0; k < 48; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / 48;
    for (double z = 4.0; z <= 6.0; z += 0.25) posts.push_back(Vec3((r - 1.0) * std::cos(a), (r - 1.0) * std::sin(a), z));
  }
  const KdTree tree(posts);
  for (const auto& s : t.sample_every(0.01)) ASSERT_GE(std::sqrt(tree.nearest(s.position).distance_sq), radius + 0.1);
  const LegClearance clearance(&tree, nullptr, radius);
  FollowConfig c;
  c.tolerance_m = 0.5;  // wide enough that the tolerance alone would cut towards the posts
  const FollowPath free_path = mission::follow_trajectory(t, {}, LegClearance(nullptr, nullptr, radius), c);
  const FollowPath f = mission::follow_trajectory(t, {}, clearance, c);
  EXPECT_TRUE(f.clearance_checked);
  EXPECT_GT(f.waypoints.size(), free_path.waypoints.size());
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < f.waypoints.size(); ++k)
    for (const Vec3& p : posts) worst = std::min(worst, point_segment(p, f.waypoints[k].position, f.waypoints[k + 1].position));
  EXPECT_GE(worst, radius - 0.006) << "brute force, to the leg test's 5 mm step";
  EXPECT_NEAR(f.min_leg_clearance_m, worst, 0.006);
  EXPECT_EQ(f.forced_legs, 0);
  // Whatever the controller does within a corner's radius keeps the drone radius too, and two
  // turns never share a leg.
  for (std::size_t k = 1; k + 1 < f.waypoints.size(); ++k) {
    const auto& w = f.waypoints[k];
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec3& p : posts) nearest = std::min(nearest, (p - w.position).norm());
    EXPECT_GE(nearest - w.corner_radius_m, radius - 1e-9) << k;
    EXPECT_LE(w.corner_radius_m, 0.49 * (w.position - f.waypoints[k - 1].position).norm() + 1e-12);
    EXPECT_LE(w.corner_radius_m, 0.49 * (f.waypoints[k + 1].position - w.position).norm() + 1e-12);
    EXPECT_LE(w.corner_radius_m, 2.0);
  }
}

TEST(FollowReduction, LegsStayAboveTheFloor) {
  // A dip to 0.2 m above a floor at 0 + 0.3 m; legs over it must not go lower than the
  // trajectory does near it, and nowhere below the floor elsewhere.
  MinimumJerk::Knots q(3, kTrajectoryDims);
  q.row(0) << 0, 0, 3, 0, 0;
  q.row(1) << 10, 0, 1.0, 0, 0;
  q.row(2) << 20, 0, 3, 0, 0;
  MinimumJerk mj;
  mj.solve(q, Eigen::VectorXd::Constant(2, 8.0));
  const Trajectory t = mj.trajectory();
  const LegClearance floor(nullptr, nullptr, 0.3, 0.9);
  FollowConfig c;
  c.tolerance_m = 0.5;
  const FollowPath f = mission::follow_trajectory(t, {}, floor, c);
  double lowest_trajectory = 1e9;
  for (const auto& s : t.sample_every(0.01)) lowest_trajectory = std::min(lowest_trajectory, s.position.z());
  for (const auto& w : f.waypoints) EXPECT_GE(w.position.z(), std::min(0.9, lowest_trajectory) - 1e-9);
}

TEST(FollowReduction, ViewpointPassTimesAreTheirKnots) {
  const Trajectory t = circle(8.0);
  std::vector<Vec3> at;
  for (int i : {1, 4, 5, 11}) {
    const double a = 2.0 * std::numbers::pi * i / 12;
    at.push_back(Vec3(8.0 * std::cos(a), 8.0 * std::sin(a), 5.0));
  }
  const auto times = mission::viewpoint_pass_times(t, at);
  ASSERT_EQ(times.size(), 4u);
  EXPECT_NEAR(times[0], 4.0, 1e-12);
  EXPECT_NEAR(times[1], 16.0, 1e-12);
  EXPECT_NEAR(times[2], 20.0, 1e-12);
  EXPECT_NEAR(times[3], 44.0, 1e-12);
  // Out of flight order, or off the trajectory: not of one plan.
  EXPECT_THROW(mission::viewpoint_pass_times(t, {at[2], at[1]}), InputError);
  EXPECT_THROW(mission::viewpoint_pass_times(t, {Vec3(0, 0, 5)}), InputError);
}

TEST(FollowReduction, BadConfigIsNamed) {
  const Trajectory t = circle(8.0);
  const LegClearance free(nullptr, nullptr, 0.3);
  FollowConfig c;
  c.tolerance_m = 0.0;
  try {
    mission::follow_trajectory(t, {}, free, c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tolerance_m"), std::string::npos);
  }
  EXPECT_THROW(mission::follow_trajectory(Trajectory{}, {}, free, FollowConfig{}), InputError);
}

// Camera runs: photos at even instants between two waypoint photos are taken by the camera (a
// count and an interval after the first); a viewpoint's photo always has its waypoint; uneven
// photos and a single photo between two keep theirs.
TEST(PhotoTriggers, EvenPhotosBetweenWaypointPhotosAreRuns) {
  const auto photo = [](double t, int viewpoint) { return mission::Photo{t, Pose{}, viewpoint}; };
  // Viewpoints at 0, 4 and 7; even photos between them; then two uneven ones to the last at 10.
  const std::vector<mission::Photo> photos = {photo(0, 0),   photo(1, -1), photo(2, -1),  photo(3, -1),
                                              photo(4, 1),   photo(5.5, -1), photo(7, 2), photo(7.6, -1),
                                              photo(9.5, -1), photo(10, -1)};
  const mission::PhotoTriggers t = mission::photo_triggers(photos);
  EXPECT_EQ(t.anchors, (std::vector<int>{0, 4, 5, 6, 7, 8, 9}));
  ASSERT_EQ(t.runs.size(), t.anchors.size());
  EXPECT_EQ(t.runs[0].count, 3);
  EXPECT_NEAR(t.runs[0].interval_s, 1.0, 1e-12);
  for (std::size_t k = 1; k < t.runs.size(); ++k) EXPECT_EQ(t.runs[k].count, 0) << k;
  EXPECT_EQ(t.triggered(), 3);
  // Every photo is an anchor or in the run of the anchor before it, at its instant.
  std::size_t k = 0;
  for (std::size_t a = 0; a < t.anchors.size(); ++a) {
    ASSERT_EQ(t.anchors[a], static_cast<int>(k));
    for (int i = 1; i <= t.runs[a].count; ++i)
      EXPECT_NEAR(photos[k + i].t_s, photos[k].t_s + i * t.runs[a].interval_s, 1e-9);
    k += 1 + static_cast<std::size_t>(t.runs[a].count);
  }
  EXPECT_EQ(k, photos.size());
}

// A run's photo off the even turn between the waypoints around it (by more than the tolerance in
// pitch or heading) is named for a waypoint of its own.
TEST(PhotoTriggers, PhotosOffTheEvenTurnAreNamed) {
  mission::FollowPath path;
  mission::FollowWaypoint a, b;
  b.t_s = 10.0;
  b.pitch_rad = deg2rad(10.0);
  b.yaw_rad = deg2rad(20.0);
  path.waypoints = {a, b};
  const auto photo = [](double t, double pitch_deg, double yaw_deg) {
    return mission::Photo{t, Pose{Vec3::Zero(), deg2rad(pitch_deg), deg2rad(yaw_deg)}, -1};
  };
  // On the even turn at 2.5 s; 20 deg of heading off at 5 s; 2 deg of pitch off at 7.5 s.
  const std::vector<mission::Photo> photos = {photo(0, 0, 0), photo(2.5, 2.5, 5), photo(5, 5, 30), photo(7.5, 9.5, 15),
                                              photo(10, 10, 20)};
  const mission::PhotoTriggers t = mission::photo_triggers(photos);
  ASSERT_EQ(t.anchors, (std::vector<int>{0, 4}));
  EXPECT_EQ(mission::photos_off_the_even_turn(path, photos, t, 3.0), (std::vector<int>{2}));
  EXPECT_EQ(mission::photos_off_the_even_turn(path, photos, t, 1.5), (std::vector<int>{2, 3}));
  // Named as aims, they join the anchors as aim-only waypoint photos, in time order.
  mission::PhotoTriggers with = t;
  with.aims = {2, 3};
  std::vector<int> of;
  const auto kept = with.waypoint_photos(photos, of);
  EXPECT_EQ(of, (std::vector<int>{0, 2, 3, 4}));
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_FALSE(kept[0].aim_only);
  EXPECT_TRUE(kept[1].aim_only);
  EXPECT_TRUE(kept[2].aim_only);
  EXPECT_FALSE(kept[3].aim_only);
}

}  // namespace
}  // namespace fcplan
