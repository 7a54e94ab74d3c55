#include "fcplan/mission/follow.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <queue>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan::mission {
namespace {

// The distance from p to the segment a -> b, and (in `t`) where on it the nearest point lies.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b, double& t) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  t = 0.0;
  if (l2 == 0.0) return (p - a).norm();
  t = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  double t;
  return point_segment_distance(p, a, b, t);
}

// The trajectory sampled every dt, with the photo instants added, and which sample is which photo.
struct Samples {
  std::vector<TrajectoryState> states;
  std::vector<int> photo;  // per sample, the photo taken there or -1
};

Samples sample(const Trajectory& trajectory, const std::vector<Photo>& photos, double dt_s) {
  struct Instant {
    double t;
    int photo;
  };
  const double total = trajectory.duration_s();
  std::vector<Instant> instants;
  const auto n = static_cast<std::size_t>(std::floor(total / dt_s + 1e-9));
  instants.reserve(n + photos.size() + 2);
  for (std::size_t k = 0; k <= n; ++k) instants.push_back({std::min(static_cast<double>(k) * dt_s, total), -1});
  instants.push_back({total, -1});
  for (std::size_t p = 0; p < photos.size(); ++p) instants.push_back({photos[p].t_s, static_cast<int>(p)});
  std::stable_sort(instants.begin(), instants.end(), [](const Instant& a, const Instant& b) { return a.t < b.t; });
  // A grid instant within a microsecond of another instant adds nothing; photos are never merged.
  std::vector<Instant> unique;
  for (const Instant& in : instants) {
    if (!unique.empty() && in.t - unique.back().t < 1e-6) {
      if (in.photo < 0) continue;
      if (unique.back().photo < 0) {
        unique.back() = in;
        continue;
      }
    }
    unique.push_back(in);
  }
  Samples s;
  s.states.reserve(unique.size());
  for (const Instant& in : unique) {
    s.states.push_back(trajectory.sample(in.t));
    s.photo.push_back(in.photo);
  }
  return s;
}

void check_inputs(const Trajectory& trajectory, const std::vector<Photo>& photos, const FollowConfig& c) {
  std::vector<std::string> problems;
  if (!(c.tolerance_m > 0.0)) problems.push_back("follow tolerance_m must be > 0 m");
  if (!(c.sample_dt_s > 0.0)) problems.push_back("follow sample_dt_s must be > 0 s");
  if (!(c.min_corner_radius_m > 0.0) || !(c.min_corner_radius_m <= c.photo_corner_radius_m) ||
      !(c.min_corner_radius_m <= c.max_corner_radius_m))
    problems.push_back("follow corner radii must satisfy 0 < min_corner_radius_m <= photo_corner_radius_m, "
                       "max_corner_radius_m");
  if (!(c.speed_step_mps > 0.0)) problems.push_back("follow speed_step_mps must be > 0 m/s");
  if (!(c.max_speed_mps > 0.0)) problems.push_back("follow max_speed_mps must be > 0 m/s");
  if (!(c.speed_hysteresis_mps >= 0.0)) problems.push_back("follow speed_hysteresis_mps must be >= 0 m/s");
  if (!problems.empty()) throw ConfigError(problems);
  if (trajectory.empty()) throw InputError("the trajectory has no pieces: there is nothing to follow");
  for (std::size_t p = 0; p < photos.size(); ++p) {
    const double t = photos[p].t_s;
    if (!(t >= 0.0 && t <= trajectory.duration_s() + 1e-9) || (p > 0 && t < photos[p - 1].t_s)) {
      std::ostringstream m;
      m << "photo " << p << " at t = " << t << " s is out of time order or outside the trajectory's 0.."
        << trajectory.duration_s() << " s; photos must follow the trajectory in time order";
      throw InputError(m.str());
    }
  }
}

// The legs found between two samples that must be kept, by the two instants: the ends of the legs
// (as sample counts after the first) and how many were forced. The samples between two instants
// are the same in every reduction of one trajectory, and so are the legs: the passes of
// follow_with_camera_runs, which add aim waypoints here and there, reduce only the stretches
// they change.
using LegMemo = std::map<std::pair<double, double>, std::pair<std::vector<std::size_t>, int>>;

// The greedy reduction: indices of the samples kept as waypoints.
class Reduction {
 public:
  Reduction(const Samples& s, const LegClearance& clearance, double tolerance_m, LegMemo* memo)
      : s_(s), clearance_(clearance), tolerance_(tolerance_m), memo_(memo) {}

  std::vector<std::size_t> run(int& forced) {
    std::vector<std::size_t> kept{0};
    const std::size_t last = s_.states.size() - 1;
    std::size_t a = 0;
    while (a < last) {
      std::size_t stop = a + 1;  // the next sample that must be kept: a photo or the end
      while (stop < last && s_.photo[stop] < 0) ++stop;
      const std::pair<double, double> key{s_.states[a].t_s, s_.states[stop].t_s};
      const auto known = memo_ ? memo_->find(key) : LegMemo::iterator{};
      if (memo_ && known != memo_->end()) {
        for (std::size_t after : known->second.first) kept.push_back(a + after);
        forced += known->second.second;
      } else {
        int f = 0;
        const std::vector<std::size_t> legs = balanced(a, stop, f);
        kept.insert(kept.end(), legs.begin(), legs.end());
        forced += f;
        if (memo_) {
          std::vector<std::size_t> after;
          for (std::size_t e : legs) after.push_back(e - a);
          memo_->emplace(key, std::make_pair(std::move(after), f));
        }
      }
      a = stop;
    }
    return kept;
  }

  double deviation(std::size_t i, std::size_t j) const {
    double worst = 0.0;
    for (std::size_t m = i + 1; m < j; ++m)
      worst = std::max(worst, point_segment_distance(pos(m), pos(i), pos(j)));
    return worst;
  }

 private:
  // The ends of the legs from a to b (b included): as few as the greedy reach forward finds, and
  // of the ways to place them between where the greedy reach forward and the greedy reach
  // backward put them (both, and points a quarter, half and three quarters between), the valid
  // one whose shortest leg is longest: a short leg leaves little room to turn (the corner radius
  // is a share of it).
  std::vector<std::size_t> balanced(std::size_t a, std::size_t b, int& forced) const {
    int unused = 0;
    const std::vector<std::size_t> forward = reach(a, b, +1, forced);
    const std::vector<std::size_t> backward = reach(b, a, -1, unused);  // from b down to a
    const std::size_t n = forward.size();
    if (backward.size() != n || n < 2) return forward;
    const auto shortest = [&](const std::vector<std::size_t>& ends) {
      double d = std::numeric_limits<double>::infinity();
      std::size_t from = a;
      for (std::size_t e : ends) {
        d = std::min(d, (pos(e) - pos(from)).norm());
        from = e;
      }
      return d;
    };
    std::vector<std::size_t> best = forward;
    double best_shortest = shortest(forward);
    for (const double share : {1.0, 0.5, 0.25, 0.75}) {
      std::vector<std::size_t> ends(n, b);
      for (std::size_t k = 0; k + 1 < n; ++k) {
        const double f = static_cast<double>(forward[k]), g = static_cast<double>(backward[n - 2 - k]);
        ends[k] = static_cast<std::size_t>(std::llround(f + share * (g - f)));
      }
      const double d = shortest(ends);
      if (d <= best_shortest || !valid(a, ends)) continue;
      best = ends;
      best_shortest = d;
    }
    return best;
  }

  bool valid(std::size_t from, const std::vector<std::size_t>& ends) const {
    for (std::size_t e : ends) {
      if (e <= from || !within_tolerance(from, e) || !clear(from, e)) return false;
      from = e;
    }
    return true;
  }

  // Greedy legs from `a` towards `b` (step +1 forward, -1 backward): each reaches the farthest
  // sample within the tolerance, or the farthest clear one below it; the ends after a, b last.
  std::vector<std::size_t> reach(std::size_t a, std::size_t b, int step, int& forced) const {
    std::vector<std::size_t> out;
    const auto next = [&](std::size_t k) { return step > 0 ? k + 1 : k - 1; };
    const auto ordered_clear = [&](std::size_t p, std::size_t q) { return step > 0 ? clear(p, q) : clear(q, p); };
    std::size_t i = a;
    while (i != b) {
      std::size_t j = next(i);
      ToleranceScan scan(*this, i, j, step);
      while (j != b && scan.reaches(next(j))) j = next(j);
      if (!ordered_clear(i, j)) {
        if (j != next(i)) {
          std::size_t lo = next(i), hi = j;  // lo is taken as clear, hi is not
          while ((step > 0 ? hi - lo : lo - hi) > 1) {
            const std::size_t mid = step > 0 ? lo + (hi - lo) / 2 : hi + (lo - hi) / 2;
            (ordered_clear(i, mid) ? lo : hi) = mid;
          }
          j = lo;
        }
        if (j == next(i) && !ordered_clear(i, j)) ++forced;  // the trajectory's own few centimetres
      }
      out.push_back(j);
      i = j;
    }
    return out;
  }

  const Vec3& pos(std::size_t k) const { return s_.states[k].position; }

  // within_tolerance(anchor, far) (or (far, anchor) backward) for a far end moved one sample at a
  // time, with the same answers, without measuring every sample again at each step (the
  // reduction's cost was this test: quadratic in a leg's samples). Moving the far end by d moves
  // the segment's point at share w from the anchor by w d, so a sample measured at distance r
  // from its nearest point there stays within r + w (the far end's path since): it is measured
  // again only once that bound reaches the tolerance.
  class ToleranceScan {
   public:
    ToleranceScan(const Reduction& r, std::size_t anchor, std::size_t far, int step)
        : r_(r), anchor_(anchor), far_(far), step_(step) {}

    // Whether the segment to `k`, the sample after the far end, keeps every sample between within
    // the tolerance; it becomes the far end when it does.
    bool reaches(std::size_t k) {
      path_ += (r_.pos(k) - r_.pos(far_)).norm();
      measured_.clear();
      if (!measure(far_, k)) return false;
      while (!due_.empty() && due_.top().path <= path_) {
        const std::size_t m = due_.top().sample;
        due_.pop();
        if (!measure(m, k)) return false;
      }
      for (const Due& d : measured_) due_.push(d);
      far_ = k;
      return true;
    }

   private:
    struct Due {
      double path;  // the far end's path at which the sample's bound reaches the tolerance
      std::size_t sample;
      bool operator<(const Due& o) const { return path > o.path; }  // the earliest on top
    };
    // As within_tolerance measures it (the segment from the earlier sample to the later); false
    // beyond the tolerance, else when to measure it again. The margin keeps the bound's rounding
    // from passing a sample that within_tolerance would reject.
    bool measure(std::size_t m, std::size_t k) {
      constexpr double kMargin = 1e-9;
      double t;
      const double d = step_ > 0 ? point_segment_distance(r_.pos(m), r_.pos(anchor_), r_.pos(k), t)
                                 : point_segment_distance(r_.pos(m), r_.pos(k), r_.pos(anchor_), t);
      if (d > r_.tolerance_) return false;
      const double share = step_ > 0 ? t : 1.0 - t;  // of the far end's motion
      const double room = r_.tolerance_ - kMargin - d;
      measured_.push_back({room <= 0.0 ? path_ : share > 0.0 ? path_ + room / share
                                                             : std::numeric_limits<double>::infinity(),
                           m});
      return true;
    }
    const Reduction& r_;
    std::size_t anchor_, far_;
    int step_;
    double path_ = 0.0;
    std::priority_queue<Due> due_;
    std::vector<Due> measured_;
  };

  bool within_tolerance(std::size_t i, std::size_t j) const {
    for (std::size_t m = i + 1; m < j; ++m)
      if (point_segment_distance(pos(m), pos(i), pos(j)) > tolerance_) return false;
    return true;
  }

  // The leg may go as low as the trajectory it replaces (the legs of a start below the ground).
  bool clear(std::size_t i, std::size_t j) const {
    double low = clearance_.floor_z();
    for (std::size_t m = i; m <= j; ++m) low = std::min(low, pos(m).z());
    return clearance_.leg_clear(pos(i), pos(j), low);
  }

  const Samples& s_;
  const LegClearance& clearance_;
  double tolerance_;
  LegMemo* memo_;  // may be null
};

// Of each adjacent leg a corner may use: two turns then leave part of the leg between them
// straight (DJI WPML: a leg must be longer than the two turns' distances together).
constexpr double kLegShare = 0.49;

// The radius of the ball around waypoint k that keeps the drone radius from the cloud and the
// floor, at most the configured one.
double ball_radius(const FollowWaypoint& w, const LegClearance& clearance, const FollowConfig& c) {
  double r = w.photo >= 0 && !w.aim_only ? c.photo_corner_radius_m : c.max_corner_radius_m;
  r = std::min(r, clearance.point_clearance(w.position) - clearance.drone_radius_m());
  if (w.position.z() >= clearance.floor_z()) r = std::min(r, w.position.z() - clearance.floor_z());
  return std::max(r, c.min_corner_radius_m);
}

void set_corner_radii(FollowPath& path, const LegClearance& clearance, const FollowConfig& c) {
  auto& w = path.waypoints;
  for (std::size_t k = 1; k + 1 < w.size(); ++k) {  // the ends are stops: 0
    w[k].ball_radius_m = ball_radius(w[k], clearance, c);
    double r = std::min(w[k].ball_radius_m, kLegShare * (w[k].position - w[k - 1].position).norm());
    r = std::min(r, kLegShare * (w[k + 1].position - w[k].position).norm());
    w[k].corner_radius_m = std::max(r, c.min_corner_radius_m);
  }
}

}  // namespace

std::vector<double> viewpoint_pass_times(const Trajectory& trajectory, const std::vector<Vec3>& positions,
                                         double tolerance_m) {
  const std::size_t knots = trajectory.pieces().size() + 1;
  const auto knot = [&](std::size_t k) { return trajectory.sample(trajectory.start_of(k)).position; };
  std::vector<double> out;
  std::size_t k = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    while (k < knots && (knot(k) - positions[v]).norm() > tolerance_m) ++k;
    if (k == knots) {
      std::ostringstream m;
      m << "the trajectory does not pass viewpoint " << v << " of the path, at (" << positions[v].x() << ", "
        << positions[v].y() << ", " << positions[v].z() << ")"
        << (out.empty() ? "" : ", after the one before it") << "; trajectory_pieces.json and path.csv are not of one plan";
      throw InputError(m.str());
    }
    out.push_back(trajectory.start_of(k));
    ++k;
  }
  return out;
}

namespace {

FollowPath follow(const Trajectory& trajectory, const std::vector<Photo>& photos, const LegClearance& clearance,
                  const FollowConfig& c, LegMemo* memo) {
  check_inputs(trajectory, photos, c);
  const Samples s = sample(trajectory, photos, c.sample_dt_s);
  FollowPath path;
  path.tolerance_m = c.tolerance_m;
  path.clearance_checked = clearance.has_cloud();
  path.samples = static_cast<int>(s.states.size());
  Reduction reduction(s, clearance, c.tolerance_m, memo);
  const std::vector<std::size_t> kept = reduction.run(path.forced_legs);

  for (std::size_t n = 0; n < kept.size(); ++n) {
    const TrajectoryState& st = s.states[kept[n]];
    FollowWaypoint w;
    w.t_s = st.t_s;
    w.position = st.position;
    w.yaw_rad = st.yaw_rad;
    w.pitch_rad = st.pitch_rad;
    w.photo = s.photo[kept[n]];
    if (w.photo >= 0) {
      // The camera's pose at the photo, on the trajectory's continuous yaw.
      const Pose& pose = photos[static_cast<std::size_t>(w.photo)].pose;
      w.yaw_rad = st.yaw_rad + angle_diff(pose.yaw_rad, st.yaw_rad);
      w.pitch_rad = pose.pitch_rad;
      w.aim_only = photos[static_cast<std::size_t>(w.photo)].aim_only;
    }
    if (n + 1 < kept.size()) {
      double fastest = 0.0;
      for (std::size_t m = kept[n]; m <= kept[n + 1]; ++m) fastest = std::max(fastest, s.states[m].velocity.norm());
      // The speed in force stays while it is within the hysteresis of this leg's: a leg whose
      // fastest speed lies near a rounding boundary does not flip it back and forth.
      const double in_force = n > 0 ? path.waypoints.back().speed_mps : -1.0;
      w.speed_mps = std::abs(fastest - in_force) <= c.speed_hysteresis_mps
                        ? in_force
                        : std::min(c.max_speed_mps,
                                   std::max(c.speed_step_mps, std::round(fastest / c.speed_step_mps) * c.speed_step_mps));
      path.max_deviation_m = std::max(path.max_deviation_m, reduction.deviation(kept[n], kept[n + 1]));
      path.min_leg_clearance_m = std::min(path.min_leg_clearance_m,
                                          clearance.segment_clearance(st.position, s.states[kept[n + 1]].position));
    }
    path.waypoints.push_back(w);
  }
  set_corner_radii(path, clearance, c);
  return path;
}

}  // namespace

FollowPath follow_trajectory(const Trajectory& trajectory, const std::vector<Photo>& photos,
                             const LegClearance& clearance, const FollowConfig& config) {
  return follow(trajectory, photos, clearance, config, nullptr);
}

int PhotoTriggers::triggered() const {
  int n = 0;
  for (const PhotoRun& r : runs) n += r.count;
  return n;
}

std::vector<Photo> PhotoTriggers::waypoint_photos(const std::vector<Photo>& photos, std::vector<int>& photo_of) const {
  photo_of.clear();
  std::size_t i = 0;
  for (int a : anchors) {
    for (; i < aims.size() && aims[i] < a; ++i) photo_of.push_back(-1 - aims[i]);
    photo_of.push_back(a);
  }
  for (; i < aims.size(); ++i) photo_of.push_back(-1 - aims[i]);
  std::vector<Photo> out;
  for (int& k : photo_of) {
    const bool aim = k < 0;
    if (aim) k = -1 - k;
    out.push_back(photos[static_cast<std::size_t>(k)]);
    out.back().aim_only = aim;
  }
  return out;
}

PhotoTriggers photo_triggers(const std::vector<Photo>& photos, const std::vector<bool>& own_waypoint, double tolerance_s) {
  PhotoTriggers out;
  const std::size_t n = photos.size();
  // Photos a + 1 .. j - 1 lie at even instants between photos a and j.
  const auto even = [&](std::size_t a, std::size_t j) {
    const double step = (photos[j].t_s - photos[a].t_s) / static_cast<double>(j - a);
    for (std::size_t k = a + 1; k < j; ++k)
      if (std::abs(photos[k].t_s - (photos[a].t_s + static_cast<double>(k - a) * step)) > tolerance_s) return false;
    return true;
  };
  std::size_t a = 0;
  while (a < n) {
    // The farthest next anchor: no further than the next viewpoint's photo (or the last photo).
    std::size_t limit = a + 1;
    const auto anchor = [&](std::size_t k) { return photos[k].viewpoint >= 0 || (k < own_waypoint.size() && own_waypoint[k]); };
    while (limit + 1 < n && !anchor(limit)) ++limit;
    std::size_t j = std::min(a + 1, n);
    for (std::size_t c = a + 2; c <= limit && c < n; ++c)
      if (even(a, c)) j = c;
    // A run of one is its own waypoint photo: a camera asked for one image takes it at once
    // (ArduPilot's IMAGE_START_CAPTURE with 1 image is a single photo).
    if (j == a + 2) j = a + 1;
    out.anchors.push_back(static_cast<int>(a));
    PhotoRun run;
    if (j < n && j > a + 1) run = {static_cast<int>(j - a - 1), (photos[j].t_s - photos[a].t_s) / static_cast<double>(j - a)};
    out.runs.push_back(run);
    a = j;
  }
  return out;
}

std::vector<int> photos_off_the_even_turn(const FollowPath& path, const std::vector<Photo>& photos,
                                          const PhotoTriggers& triggers, double tolerance_deg) {
  std::vector<int> out;
  const auto& w = path.waypoints;
  if (w.size() < 2) return out;
  std::size_t a = 0;
  for (std::size_t r = 0; r < triggers.anchors.size(); ++r)
    for (int i = 1; i <= triggers.runs[r].count; ++i) {
      const auto k = static_cast<std::size_t>(triggers.anchors[r] + i);
      const Photo& p = photos[k];
      while (a + 2 < w.size() && w[a + 1].t_s <= p.t_s) ++a;
      const FollowWaypoint &from = w[a], &to = w[a + 1];
      const double u = std::clamp((p.t_s - from.t_s) / std::max(to.t_s - from.t_s, 1e-9), 0.0, 1.0);
      const double pitch = from.pitch_rad + u * (to.pitch_rad - from.pitch_rad);
      const double yaw = from.yaw_rad + u * (to.yaw_rad - from.yaw_rad);
      const double off = std::max(std::abs(p.pose.pitch_rad - pitch), std::abs(angle_diff(p.pose.yaw_rad, yaw)));
      if (off > deg2rad(tolerance_deg)) out.push_back(static_cast<int>(k));
    }
  return out;
}

FollowPath follow_with_camera_runs(const Trajectory& trajectory, const std::vector<Photo>& photos,
                                   const LegClearance& clearance, const FollowConfig& config, double aim_tolerance_deg,
                                   PhotoTriggers& triggers) {
  triggers = photo_triggers(photos);
  std::vector<int> photo_of;
  LegMemo memo;
  const auto reduce = [&] { return follow(trajectory, triggers.waypoint_photos(photos, photo_of), clearance, config, &memo); };
  FollowPath path = reduce();
  constexpr int kAimPasses = 4;
  for (int pass = 0; pass < kAimPasses; ++pass) {
    std::vector<int> off = photos_off_the_even_turn(path, photos, triggers, aim_tolerance_deg);
    off.erase(std::remove_if(off.begin(), off.end(),
                             [&](int k) { return std::binary_search(triggers.aims.begin(), triggers.aims.end(), k); }),
              off.end());
    if (off.empty()) break;
    std::vector<int> aims;
    std::merge(triggers.aims.begin(), triggers.aims.end(), off.begin(), off.end(), std::back_inserter(aims));
    triggers.aims = std::move(aims);
    path = reduce();
  }
  return path;
}

}  // namespace fcplan::mission
