// Flying the optimised trajectory itself (issue 26): the fewest straight legs that stay within a
// tolerance of the trajectory and clear of the cloud, waypoints flown through without stopping,
// each with the trajectory's heading, pitch and speed, and a waypoint at every photo.
//
// The reduction (greedy, like a string pulled along the trajectory): from each kept sample, the
// leg reaches the farthest sample such that every trajectory sample in between lies within the
// tolerance of it; if that leg fails the clearance test (LegClearance), the farthest clear one
// below it is taken (bisection). Photos, the start and the end are always kept. A leg between two
// consecutive samples (a chord of a few centimetres of the checked trajectory) is always kept.
// Because the trajectory runs continuously from one end of a leg to the other, every point of
// the leg also lies within the tolerance of the trajectory (up to the sampling step), so the
// polyline and the trajectory are within the tolerance of each other both ways.
#pragma once

#include <limits>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/mission/leg_clearance.hpp"
#include "fcplan/trajectory/trajectory.hpp"

namespace fcplan::mission {

// A photo along the trajectory: when it is taken, and the camera pose (a row of photos.csv, or a
// viewpoint where the trajectory passes it).
struct Photo {
  double t_s = 0.0;
  Pose pose;
  int viewpoint = -1;  // row of viewpoints.csv, -1 for a photo between viewpoints
  bool aim_only = false;  // a waypoint that aims the camera at this pose without taking a photo
                          // (it gets the corner radius of a waypoint without a photo)
};

// When the trajectory passes each of `positions` (viewpoints in flight order): viewpoints are
// knots with a fixed position (trajectory/problem.hpp), found in order among the pieces' ends.
// Throws InputError naming the viewpoint (its index in `positions`) when no later knot lies within
// `tolerance_m` of it: the trajectory is then not the one planned through these viewpoints.
std::vector<double> viewpoint_pass_times(const Trajectory& trajectory, const std::vector<Vec3>& positions,
                                         double tolerance_m = 0.01);

// The photos the camera takes by itself. A photo at a waypoint (an anchor: each viewpoint's, the
// first and the last, and any that no run reproduces) starts a run: `count` more photos, one every
// `interval_s` after it (MAVLink IMAGE_START_CAPTURE with an interval and a count; WPML
// multipleTiming), so that they need no waypoints of their own. A run holds the photos up to the
// next anchor when their times are evenly spaced from the anchor (within `tolerance_s`), as the
// photo stage spaces them between viewpoints (capture/photos.hpp), and when there are at least
// two (a camera asked for one image takes it at once).
struct PhotoRun {
  int count = 0;           // photos after the anchor's own, before the next anchor
  double interval_s = 0.0; // between consecutive photos of the run, the anchor's first
};
struct PhotoTriggers {
  std::vector<int> anchors;    // indices into the photos, increasing
  std::vector<PhotoRun> runs;  // per anchor: the run it starts
  std::vector<int> aims;       // photos of runs that get an aim-only waypoint (increasing)
  int triggered() const;       // photos in the runs
  // The photos follow_trajectory keeps a waypoint at: the anchors, and the aims (aim_only), in
  // time order; `photo_of` gets, for each, its index into `photos`.
  std::vector<Photo> waypoint_photos(const std::vector<Photo>& photos, std::vector<int>& photo_of) const;
};
// `own_waypoint` (per photo, or empty) names photos that must be anchors too.
PhotoTriggers photo_triggers(const std::vector<Photo>& photos, const std::vector<bool>& own_waypoint = {},
                             double tolerance_s = 1e-3);

struct FollowConfig {
  double tolerance_m = 0.2;            // the polyline and the trajectory stay this close to each other
  double sample_dt_s = 0.01;           // trajectory samples the reduction works on (2 cm at 2 m/s)
  double max_corner_radius_m = 2.0;    // largest acceptance radius (turn damping distance) handed out
  double photo_corner_radius_m = 1.0;  // at a photo: the controller counts the point reached at most
                                       // this far ahead, so the photo is taken within it
  double min_corner_radius_m = 0.1;    // smallest one handed out (PX4 reads 0 as "use NAV_ACC_RAD")
  double speed_step_mps = 0.5;         // leg speeds are rounded to a multiple of this (each change of
                                       // speed is a mission item: 0.5 m/s changes the estimate by < 1 %)
  double max_speed_mps = std::numeric_limits<double>::infinity();  // and at most this (limits.v_max_mps)
  double speed_hysteresis_mps = 0.35;  // a leg keeps the speed before it while its own fastest is
                                       // within this of it (fewer speed items again)
};

struct FollowWaypoint {
  double t_s = 0.0;              // when the trajectory passes here
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;          // the trajectory's (unwrapped) yaw here; the photo's at a photo
  double pitch_rad = 0.0;
  double speed_mps = 0.0;        // cruise speed of the leg from here to the next waypoint: the
                                 // trajectory's fastest there, to the nearest speed_step_mps, at most
                                 // max_speed_mps, or the leg before's within speed_hysteresis_mps (0 at the end)
  double corner_radius_m = 0.0;  // how far ahead the controller may start turning (0 at the ends)
  double ball_radius_m = 0.0;    // the clear ball's radius alone, before the legs' share (for a
                                 // controller with one radius for all, which fits it to short legs itself)
  int photo = -1;                // index into the photos, -1 when no photo is taken here
  bool aim_only = false;         // that photo is aim_only: no photo is taken
};

struct FollowPath {
  std::vector<FollowWaypoint> waypoints;  // from the start (t = 0) to the end, in flight order
  double tolerance_m = 0.0;               // FollowConfig::tolerance_m
  bool clearance_checked = false;         // the legs were tested against a cloud
  double max_deviation_m = 0.0;           // largest distance of a trajectory sample from its leg
  double min_leg_clearance_m = std::numeric_limits<double>::infinity();  // of the legs from the cloud
  int samples = 0;                        // trajectory samples the reduction worked on
  int forced_legs = 0;                    // sample-to-sample legs kept although a test failed there
};

// The waypoints, speeds and corner radii for flying `trajectory` through its photos. `photos` must
// be in time order (InputError otherwise, naming the photo). The corner radius at a waypoint is
// the largest of at most max_corner_radius_m (photo_corner_radius_m at a photo) such that the
// ball of that radius around it keeps the drone radius from the cloud and the floor, and at most
// 45 % of each adjacent leg (so that two turns never overlap, as DJI WPML requires); whatever the
// controller does inside that ball is then as safe as the legs.
FollowPath follow_trajectory(const Trajectory& trajectory, const std::vector<Photo>& photos,
                             const LegClearance& clearance, const FollowConfig& config);

// The photos of camera runs whose aim the flight cannot give them: a run's photo is taken between
// two waypoints, and the camera turns evenly from one's pitch and heading to the next's, so a
// photo whose own pitch or heading lies more than `tolerance_deg` off that even turn at its
// instant needs a waypoint that aims there (PhotoTriggers::aims; increasing photo indices).
std::vector<int> photos_off_the_even_turn(const FollowPath& path, const std::vector<Photo>& photos,
                                           const PhotoTriggers& triggers, double tolerance_deg);

// The default aim tolerance (`fcplan export --aim-tolerance`).
inline constexpr double kDefaultAimToleranceDeg = 10.0;

// The follow path `fcplan export` flies (and the sorties' budget times): photos evenly spaced
// between two waypoint photos are the camera's own runs, not waypoints, and a run photo whose aim
// the even turn misses by more than `aim_tolerance_deg` gets an aim-only waypoint; again, as the
// waypoints move, until every run photo is within it (at most 4 passes). `triggers` gets the runs
// and the aims.
FollowPath follow_with_camera_runs(const Trajectory& trajectory, const std::vector<Photo>& photos,
                                   const LegClearance& clearance, const FollowConfig& config, double aim_tolerance_deg,
                                   PhotoTriggers& triggers);

}  // namespace fcplan::mission
