// The photo schedule (capture/photos.hpp) on a flat wall flown parallel to it, where the footprint
// of each photo is known: the front overlap of consecutive photos holds, without photos wasted.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "wall_flight.hpp"
#include "fcplan/capture/photos.hpp"
#include "fcplan/core/angles.hpp"

namespace fcplan {
namespace {

constexpr double kWallDistance = test::WallFlight::kDistance;

// The wall at 0.1 m spacing (wall_flight.hpp).
struct Wall : test::WallFlight {
  Wall() : WallFlight(0.1) {}
};

CaptureStageConfig capture_config(double front_overlap) {
  PlannerConfig c = test::paper_config();
  c.capture.front_overlap = front_overlap;
  return CaptureStageConfig(c);
}

TEST(PhotoSchedule, ConsecutivePhotosOfAWallFlownParallelOverlapAsAsked) {
  const Wall wall;
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.2);
  // The footprint's width along the wall: 2 D tan(hfov / 2) = 7.67 m for 75 deg.
  const double width = 2.0 * kWallDistance * std::tan(deg2rad(75.0) / 2.0);
  for (const double goal : {0.6, 0.7, 0.8}) {
    const PhotoSchedule s = schedule_photos(wall.flight, occupied, capture_config(goal));
    ASSERT_GE(s.photos.size(), 3u);
    EXPECT_EQ(s.at_viewpoints, 2);
    EXPECT_EQ(s.photos.front().viewpoint, 0);
    EXPECT_EQ(s.photos.back().viewpoint, 1);
    EXPECT_EQ(s.short_overlaps, 0);
    for (std::size_t k = 1; k < s.photos.size(); ++k) {
      EXPECT_GT(s.photos[k].t_s, s.photos[k - 1].t_s);
      const double step = s.photos[k].pose.position.y() - s.photos[k - 1].pose.position.y();
      const double overlap = 1.0 - step / width;  // of two equal footprints shifted by `step`
      EXPECT_GE(overlap, goal) << "goal " << goal << ", photo " << k;
      // Not wasteful: no closer than 0.15 of a footprint beyond the goal, except before the last
      // viewpoint's photo, which comes where the flight ends.
      if (k + 1 < s.photos.size()) {
        EXPECT_LE(overlap, goal + 0.15) << "goal " << goal << ", photo " << k;
      }
    }
  }
}

TEST(PhotoSchedule, AnIntervalTakesAPhotoEveryIntervalBesidesTheViewpoints) {
  const Wall wall;
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.2);
  PlannerConfig c = test::paper_config();
  c.capture.interval_s = 2.0;
  const PhotoSchedule s = schedule_photos(wall.flight, occupied, CaptureStageConfig(c));
  EXPECT_EQ(s.at_viewpoints, 2);
  // 40 s of flight: photos at 2, 4, ..., 38 between the viewpoints' at 0 and 40.
  EXPECT_EQ(s.between, 19);
  for (const Photo& p : s.photos)
    if (p.viewpoint < 0) {
      EXPECT_NEAR(std::remainder(p.t_s, 2.0), 0.0, 1e-6) << p.t_s;
    }
}

// Spaced evenly for the mission's camera runs: as many photos as the overlap rule placed, at even
// instants between the viewpoints' photos, on the flight (its pose there), a photo added for views
// kept where it is with the photos around it; on the wall flown at constant speed even instants
// are even steps, so the overlap still holds.
TEST(PhotoSchedule, SpacedEvenlyBetweenViewpointsKeepsTheCountAndTheOverlap) {
  const Wall wall;
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.2);
  const CaptureStageConfig config = capture_config(0.7);
  PhotoSchedule s = schedule_photos(wall.flight, occupied, config);
  const std::size_t n = s.photos.size();
  ASSERT_GE(n, 4u);
  space_photos_evenly(s, wall.flight, occupied, config);
  ASSERT_EQ(s.photos.size(), n);
  const double step = 40.0 / static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(s.photos[k].t_s, step * static_cast<double>(k), 1e-9) << k;
    EXPECT_LT((s.photos[k].pose.position - Vec3(-kWallDistance, -20.0 + s.photos[k].t_s, 5.0)).norm(), 1e-9);
    if (k > 0) {
      EXPECT_GE(s.photos[k].t_s - s.photos[k - 1].t_s, config.capture.advanced.min_photo_interval_s);
    }
  }
  EXPECT_EQ(s.short_overlaps, 0);
  EXPECT_GE(s.min_overlap, 0.7);

  // A photo added for views between the viewpoints keeps its instant, and the photos either side
  // of it are spaced evenly from a viewpoint's photo to it and from it to the other's.
  PhotoSchedule v = schedule_photos(wall.flight, occupied, config);
  const double added_t = 0.5 * (v.photos[1].t_s + v.photos[2].t_s);
  v.photos.insert(v.photos.begin() + 2, Photo{added_t, wall.flight.samples[5].pose, -1, true});
  space_photos_evenly(v, wall.flight, occupied, config);
  ASSERT_EQ(v.photos.size(), n + 1);
  EXPECT_TRUE(v.photos[2].for_views);
  EXPECT_EQ(v.photos[2].t_s, added_t);
  EXPECT_NEAR(v.photos[1].t_s, 0.5 * added_t, 1e-9);
  const double after = (40.0 - added_t) / static_cast<double>(n - 2);
  for (std::size_t k = 3; k < n; ++k) EXPECT_NEAR(v.photos[k].t_s, added_t + after * static_cast<double>(k - 2), 1e-9) << k;
  // A check that refuses every stretch keeps the overlap rule's instants.
  PhotoSchedule kept = schedule_photos(wall.flight, occupied, config);
  const std::vector<Photo> rule = kept.photos;
  space_photos_evenly(kept, wall.flight, occupied, config, [](const auto&, const auto&) { return false; });
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(kept.photos[k].t_s, rule[k].t_s) << k;
}

}  // namespace
}  // namespace fcplan
