// The plan's CSV files (output contract) and the original FC-Planner's trajectory text format.
//   viewpoints.csv  x,y,z,pitch,yaw,subspace
//   path.csv        x,y,z,pitch,yaw,viewpoint        (viewpoint = row of viewpoints.csv or -1)
//   trajectory.csv  t,x,y,z,pitch,yaw,vx,vy,vz
//   photos.csv      t,x,y,z,pitch,yaw,viewpoint      (the photo schedule along trajectory.csv, in
//                                                     time order; viewpoint = row of viewpoints.csv
//                                                     the photo is taken at, or -1 between them)
//   FC-Planner      TIMESTAMP: t, X: x, Y: y, Z: z, PITCH: p, YAW: y
// Readers accept the columns in any order and extra columns; a missing column, a malformed number
// or a non-finite value is an InputError naming the file, the line and the column.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/planning/coverage_path.hpp"

namespace fcplan::io {

struct ViewpointRow {
  Pose pose;
  int subspace = 0;
};

// One photo of the schedule: when and from where it is taken along the trajectory.
struct PhotoRow {
  double t_s = 0.0;
  Pose pose;
  int viewpoint = -1;
};

struct TrajectorySample {
  double t_s = 0.0;
  Pose pose;
  Vec3 velocity_mps = Vec3::Zero();
};

std::vector<ViewpointRow> read_viewpoints_csv(const std::string& path);
void write_viewpoints_csv(const std::string& path, const std::vector<ViewpointRow>& rows);

std::vector<Waypoint> read_path_csv(const std::string& path);
void write_path_csv(const std::string& path, const std::vector<Waypoint>& waypoints);

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path);
void write_trajectory_csv(const std::string& path, const std::vector<TrajectorySample>& samples);

// Rows must be in time order (t not decreasing): a reader of a schedule out of order throws,
// naming the line, since every consumer (render, export) takes the photos in flight order.
std::vector<PhotoRow> read_photos_csv(const std::string& path);
void write_photos_csv(const std::string& path, const std::vector<PhotoRow>& rows);

// unseen.csv: the evaluation points no viewpoint sees, with why (pipeline/unseen_reasons.hpp):
// `point` indexes the evaluation cloud, x, y, z in the input frame, `reason` the UnseenCause code
// (0 not_chosen, 1 gimbal, 2 clearance, 3 airspace, 4 enclosed, 5 occluded_everywhere), numeric
// so that a point-cloud tool loads it as a scalar field.
struct UnseenRow {
  std::uint32_t point = 0;
  Vec3 position = Vec3::Zero();
  int reason = 0;
};
std::vector<UnseenRow> read_unseen_csv(const std::string& path);
void write_unseen_csv(const std::string& path, const std::vector<UnseenRow>& rows);

// The original implementation's trajectory files (../shared/reference/fc-planner/*.txt).
std::vector<TimedPose> read_fcplanner_trajectory(const std::string& path);

// A trajectory from either format, told apart by content.
std::vector<TimedPose> read_any_trajectory(const std::string& path);

}  // namespace fcplan::io
