// Photos for multi-view coverage (capture/multiview.hpp) on a flat wall flown parallel to it: a
// sparse schedule leaves the wall short of three photos; the added photos bring every point the
// flight can see three times, from directions 10 degrees apart, to the rule, keeping the photos
// half a second apart. Checked with the metric's own counting (eval::photo_views).
#include "fcplan/capture/multiview.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "wall_flight.hpp"
#include "fcplan/eval/photo_views.hpp"

namespace fcplan {
namespace {

// The wall at 0.2 m spacing (wall_flight.hpp).
struct Wall : test::WallFlight {
  Wall() : WallFlight(0.2) {}
};

PlannerConfig wall_config(int min_views) {
  PlannerConfig c = test::paper_config();
  c.capture.interval_s = 4.0;  // photos 4 m apart, a footprint 7.7 m wide: most points in one or two
  c.capture.min_views = min_views;
  c.capture.min_triangulation_deg = 10.0;
  c.eval.voxel_m = 0.2;
  return c;
}

TEST(MultiViewPhotos, AddedPhotosBringTheWallToThreeViewsTenDegreesApart) {
  const Wall wall;
  const PlannerConfig c = wall_config(3);
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.4);
  PhotoSchedule s = schedule_photos(wall.flight, occupied, CaptureStageConfig(c));
  const std::size_t before = s.photos.size();
  const MultiViewPhotos m = add_photos_for_views(s, wall.flight, wall.points, CaptureStageConfig(c), 0.2);
  EXPECT_GT(m.added, 0);
  EXPECT_EQ(s.photos.size(), before + static_cast<std::size_t>(m.added));
  EXPECT_EQ(s.for_views, m.added);
  EXPECT_LT(m.short_after, m.short_before);
  for (std::size_t k = 1; k < s.photos.size(); ++k)
    EXPECT_GE(s.photos[k].t_s - s.photos[k - 1].t_s, c.capture.advanced.min_photo_interval_s - 1e-9) << k;

  std::vector<TimedPose> photos;
  for (const Photo& p : s.photos) photos.push_back({p.t_s, p.pose});
  eval::PhotoViews views;
  eval::capture_metrics(wall.points, photos, EvalStageConfig(c), &views);
  // The flight's view spans y in [-20 - 3.8, 20 + 3.8] at the wall's mid-height; well inside it,
  // every point is covered (its views are known: the flight sees it for ~7 s).
  int inside = 0;
  for (std::size_t i = 0; i < wall.points.size(); ++i) {
    const Vec3& p = wall.points[i];
    if (std::abs(p.y()) > 18.0 || std::abs(p.z() - 5.0) > 2.0) continue;
    ++inside;
    EXPECT_TRUE(views.covered(i, 3, 10.0)) << "point " << p.transpose() << " seen " << views.count[i];
  }
  EXPECT_GT(inside, 1000);
}

TEST(MultiViewPhotos, OneViewAddsNothing) {
  const Wall wall;
  const PlannerConfig c = wall_config(1);
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.4);
  PhotoSchedule s = schedule_photos(wall.flight, occupied, CaptureStageConfig(c));
  const std::vector<Photo> photos = s.photos;
  const MultiViewPhotos m = add_photos_for_views(s, wall.flight, wall.points, CaptureStageConfig(c), 0.2);
  EXPECT_EQ(m.added, 0);
  ASSERT_EQ(s.photos.size(), photos.size());
  for (std::size_t k = 0; k < photos.size(); ++k) EXPECT_EQ(s.photos[k].t_s, photos[k].t_s);
}

// ViewsKept lets a stretch move only when the wall's points seen by min_views photos do not fall:
// the same photos again, or moved along the wall by a sample, pass; turned away from the wall, they
// do not, and a refused stretch leaves the counts as they were.
TEST(MultiViewPhotos, ViewsKeptRefusesAStretchThatLosesViews) {
  const Wall wall;
  PlannerConfig c = wall_config(3);
  c.capture.interval_s = 1.0;  // a photo a metre: each point in about seven
  const SparseOccupancy occupied = SparseOccupancy::of_points(wall.points, 0.4);
  const PhotoSchedule s = schedule_photos(wall.flight, occupied, CaptureStageConfig(c));
  ASSERT_GT(s.photos.size(), 20u);
  ViewsKept keep(s, wall.points, CaptureStageConfig(c), 0.2);
  const std::vector<Photo> stretch(s.photos.begin() + 5, s.photos.begin() + 15);
  std::vector<Photo> away = stretch;
  for (Photo& p : away) p.pose.yaw_rad += 3.14159;
  EXPECT_FALSE(keep(stretch, away));
  EXPECT_TRUE(keep(stretch, stretch));
  std::vector<Photo> along = stretch;
  for (Photo& p : along) p.pose.position.y() += 0.1;
  EXPECT_TRUE(keep(stretch, along));  // in the middle of the flight, the others see the same points
  EXPECT_FALSE(keep(along, away));
}

}  // namespace
}  // namespace fcplan
