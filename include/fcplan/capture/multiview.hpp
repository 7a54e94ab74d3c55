// Photos for multi-view coverage (capture.min_views K, capture.min_triangulation_deg): after the
// overlap schedule, the points of the cloud that its photos leave short of the rule (fewer than K
// photos see them, or none two of them from directions the angle apart) get photos of their own,
// at instants of the flight that see them, chosen by the greedy K-cover (viewpoints/k_cover.hpp)
// over the trajectory's samples, the schedule's photos counted as views already. No photo comes
// within capture.advanced.min_photo_interval_s of another (at most two a second), so where the
// schedule is dense already none can be added: capture.advanced.repair_viewpoints adds viewpoints
// for what is left (viewpoints/multiview_repair.hpp).
// "Sees" is the coverage metric's (eval/coverage_model.hpp): frustum, range, occlusion.
#pragma once

#include <memory>
#include <vector>

#include "fcplan/capture/photos.hpp"
#include "fcplan/viewpoints/k_cover.hpp"

namespace fcplan {

struct MultiViewPhotos {
  std::size_t targets = 0;       // the cloud's occupied voxels (eval.voxel_m), one target each
  std::size_t short_before = 0;  // of them, short of the rule under the schedule's photos
  std::size_t short_after = 0;   // ... and with the photos added
  int added = 0;
  double time_ms = 0.0;
};

// Adds the photos to `schedule` (kept in time order; `between` and `for_views` count them) and
// returns what they did. `voxel_m`: the coverage metric's occlusion grid (eval.voxel_m).
MultiViewPhotos add_photos_for_views(PhotoSchedule& schedule, const TimedFlight& flight, const std::vector<Vec3>& cloud,
                                     const CaptureStageConfig& config, double voxel_m);

// A check for space_photos_evenly (StretchCheck) that keeps the multi-view coverage the photos
// have: a stretch is moved only when the targets (as add_photos_for_views takes them) seen by at
// least capture.min_views photos, weighted by their points, do not fall. It keeps each target's
// count of photos seeing it, updated with each stretch it lets move.
class ViewsKept {
 public:
  ViewsKept(const PhotoSchedule& schedule, const std::vector<Vec3>& cloud, const CaptureStageConfig& config, double voxel_m);
  bool operator()(const std::vector<Photo>& before, const std::vector<Photo>& after);

 private:
  struct State;
  std::shared_ptr<State> state_;  // shared: a StretchCheck is a copyable std::function
};

}  // namespace fcplan
