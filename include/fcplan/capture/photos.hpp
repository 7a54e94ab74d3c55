// The photo schedule: when the camera fires along the flight (photos.csv). A photo at every
// viewpoint, as the drone passes it; between viewpoints, photos spaced so that the footprints of
// consecutive photos on the surface overlap by at least capture.front_overlap (or one every
// capture.interval_s), never two closer than capture.advanced.min_photo_interval_s; then
// (space_photos_evenly) the photos between two viewpoints' moved to even instants, as many, so
// that a camera's interval run takes them (docs/cameras.md).
//
// A photo's footprint is sampled by rays through a grid over its image, cast into the cloud's
// occupied voxels (at the map's resolution) up to the camera's range: where they first meet the surface. The overlap of
// two photos is the smaller of the shares of each one's footprint samples that lie in the other's
// frustum and range, less half a ray spacing (so the sampled share never overstates the area's).
// Values in, a schedule out; no I/O. Parallel over the candidate instants (oneTBB), deterministic.
#pragma once

#include <functional>
#include <vector>

#include "fcplan/core/camera.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/planning/coverage_path.hpp"
#include "fcplan/trajectory/optimise.hpp"

namespace fcplan {

struct Photo {
  double t_s = 0.0;
  Pose pose;
  int viewpoint = -1;  // the viewpoint it is taken at, or -1 between viewpoints
  bool for_views = false;  // added for multi-view coverage (multiview.hpp)
};

// The flight as the schedule sees it: the poses at the candidate instants for photos between
// viewpoints (increasing t), and the pose at which the flight passes each viewpoint (its first pass).
struct TimedFlight {
  std::vector<TimedPose> samples;
  std::vector<Photo> viewpoints;  // in time order, viewpoint >= 0
};

// The trajectory's samples (every trajectory.sample_dt_s) and its states at the instants it passes
// the path's viewpoints.
TimedFlight timed_flight(const TrajectoryResult& trajectory, const CoveragePath& path);

struct PhotoSchedule {
  std::vector<Photo> photos;      // in time order
  int at_viewpoints = 0;
  int between = 0;
  int for_views = 0;              // of `between`: added for capture.min_views (multiview.hpp)
  int short_overlaps = 0;         // consecutive photos whose overlap is below the goal (the rate cap held)
  double min_overlap = 1.0;       // the smallest overlap of consecutive photos (overlap spacing only)
  double time_ms = 0.0;
};

// Samples of a photo's footprint: the surface points its rays meet (see the top of this file).
class FootprintSampler {
 public:
  FootprintSampler(const SparseOccupancy& occupied, const Camera& camera, int rays_across);
  std::vector<Vec3> footprint(const Pose& pose) const;
  // The overlap of two photos from their footprints (1 when neither sees any surface, 0 when only
  // one does).
  double overlap(const Pose& a, const std::vector<Vec3>& fa, const Pose& b, const std::vector<Vec3>& fb) const;

 private:
  const SparseOccupancy& occupied_;
  Camera camera_;
  int nx_, ny_;
};

// Throws ConfigError for a bad config.
PhotoSchedule schedule_photos(const TimedFlight& flight, const SparseOccupancy& occupied, const CaptureStageConfig& config);

// The photos between two that must keep their instants (each viewpoint's, the first, the last and
// those added for views) moved to even instants, as many as there were: a camera started at the
// first with one interval and a count then takes them one for one, and a mission triggers them
// instead of flying to each (mission/follow.hpp, PhotoRun). The poses are the flight's at the new
// instants; the mean gap is at least the old one's, so no two photos come closer than
// capture.advanced.min_photo_interval_s. Photos added for views keep their instants too (they
// bound stretches); with `keep`, so does each stretch it refuses (asked in flight order with the stretch's
// photos before and after; it is not asked again). The overlap figures are recomputed. Call it last.
using StretchCheck = std::function<bool(const std::vector<Photo>& before, const std::vector<Photo>& after)>;
void space_photos_evenly(PhotoSchedule& schedule, const TimedFlight& flight, const SparseOccupancy& occupied,
                         const CaptureStageConfig& config, const StretchCheck& keep = {});

}  // namespace fcplan
