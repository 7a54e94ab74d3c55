// plan_sorties: the split of the single flight into sorties, their planning, and their drones
// (sorties.hpp).
#include "fcplan/pipeline/sorties.hpp"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/geometry/sparse_occupancy.hpp"
#include "fcplan/mission/follow_estimate.hpp"
#include "fcplan/pipeline/pipeline.hpp"
#include "fcplan/planning/leg_cache.hpp"
#include "fcplan/planning/safe_space.hpp"

namespace fcplan {
namespace {

using Clock = std::chrono::steady_clock;

// Rounds of splitting a sortie again whose checked flight exceeded the budget.
constexpr int kResplitRounds = 8;
// Rounds of the whole split again with the cap the flown sorties call for, before single sorties are
// split again: the missions run 20-25 % over the trajectories on MBS, more on short sorties.
constexpr int kRecalibrations = 2;
// The first split's cap: the budget shrunk by the single flight's own share of mission over
// trajectory, and by this much more (sorties differ from one another).
constexpr double kPriorMargin = 0.97;
// `fcplan export` rebuilds the map in the input frame, so its mission estimate differs from the
// planner's a little (MBS, B = 300 s: 262 against 264 s); a mission is held to the budget less this share.
constexpr double kMissionMargin = 0.01;
// Caps tried for the makespan of several drones, between the longest round trip and the budget.
constexpr int kCapSteps = 60;

// What a sortie asks of the battery: its trajectory, or its mission with the export's margin.
double need_s(const Sortie& s) { return std::max(s.duration_s(), s.mission_s / (1.0 - kMissionMargin)); }

std::vector<Vec3> homes_of(const PlannerConfig& config) {
  const int k = std::max(1, config.mission.drones);
  std::vector<Vec3> out;
  if (!config.mission.homes_m.empty())
    for (const auto& h : config.mission.homes_m) out.emplace_back(h[0], h[1], h[2]);
  else
    out.assign(static_cast<std::size_t>(k), config.mission.home_m.value_or(*config.scene.start_m));
  return out;
}

std::string position_text(const Vec3& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// A run of the single flight's viewpoints [first, last) flown from home to home by one drone.
struct Piece {
  int first = 0, last = 0;
  int drone = 0;
  double estimate_s = 0.0;
};

// The estimates the split works on: when the single flight passes each viewpoint, and each
// home's legs to every viewpoint (rest to rest, along the straight leg where it is free, else
// along it still: a lower bound, which the sorties' own checked flights correct).
// Positions are those of a rotation of the closed single flight (the split may begin anywhere in
// it, at a subspace boundary): `order` gives the viewpoint at each.
struct SplitModel {
  std::vector<int> order;                   // per position, the viewpoint (flight order rotated)
  std::vector<double> pass_s;               // per position
  std::vector<std::vector<double>> home_s;  // per drone, per position
  std::vector<int> subspace;                // per position
  double tour_s = 0.0;                      // the closed single flight's duration

  int size() const { return static_cast<int>(pass_s.size()); }
  double estimate(int first, int last, int drone) const {
    return home_s[drone][first] + (pass_s[last - 1] - pass_s[first]) + home_s[drone][last - 1];
  }
  // The drone whose home makes the piece shortest (one home: drone 0).
  int nearest_drone(int first, int last) const {
    int best = 0;
    for (int d = 1; d < static_cast<int>(home_s.size()); ++d)
      if (estimate(first, last, d) < estimate(first, last, best)) best = d;
    return best;
  }
};

SplitModel split_model(const Plan& plan, const std::vector<Vec3>& homes, const PlannerConfig& config) {
  SplitModel m;
  const auto& vps = plan.viewpoints.viewpoints;
  const int n = static_cast<int>(vps.size());
  m.pass_s.assign(static_cast<std::size_t>(n), -1.0);
  const auto& wps = plan.planning.path.waypoints;
  const auto& times = plan.trajectory->waypoint_times_s;
  for (std::size_t w = 0; w < wps.size() && w < times.size(); ++w) {
    const int v = wps[w].viewpoint;
    if (v >= 0 && v < n && m.pass_s[v] < 0.0) m.pass_s[v] = times[w];
  }
  for (int v = 1; v < n; ++v) m.pass_s[v] = std::max(m.pass_s[v], m.pass_s[v - 1]);
  for (int v = 0; v < n; ++v) m.order.push_back(v);
  m.tour_s = plan.trajectory->execution_time_s;
  for (const Viewpoint& v : vps) m.subspace.push_back(v.subspace);
  const SafeSpace space(plan.viewpoints.map, config.scene.flight_floor_m());
  for (const Vec3& home : homes) {
    LegCache legs(space, vps, home, config.limits);
    LegCache::Pairs pairs;
    for (int v = 0; v < n; ++v) pairs.emplace_back(kStart, v);
    legs.check(pairs);  // a blocked leg keeps its straight length, a lower bound: the split's check catches it
    std::vector<double> h(static_cast<std::size_t>(n));
    for (int v = 0; v < n; ++v)
      h[v] = std::max(rest_to_rest_s(legs.length(kStart, v), config.limits), legs.cost(kStart, v));
    m.home_s.push_back(std::move(h));
  }
  return m;
}

// The model with position r first: the flight from there round to r - 1, through home between the
// last viewpoint and the first (which takes the single flight's time from the one to home and on).
SplitModel rotated(const SplitModel& m, int r) {
  const int n = m.size();
  SplitModel out;
  out.tour_s = m.tour_s;
  out.home_s.resize(m.home_s.size());
  for (int i = 0; i < n; ++i) {
    const int j = (r + i) % n;
    out.order.push_back(m.order[j]);
    out.pass_s.push_back(m.pass_s[j] + (j < r ? m.tour_s : 0.0));
    out.subspace.push_back(m.subspace[j]);
    for (std::size_t d = 0; d < m.home_s.size(); ++d) out.home_s[d].push_back(m.home_s[d][j]);
  }
  return out;
}

// The cuts of positions [first, last) into pieces of at most `cap_s` each (estimated) that
// minimise the summed estimate plus kInsideSubspaceCut per cut inside a subspace; exact for the
// order (dynamic programming over the cut positions). A viewpoint whose own round trip exceeds the
// cap becomes a piece of its own.
std::vector<Piece> split(const SplitModel& m, int first, int last, double cap_s) {
  const int n = last - first;
  std::vector<double> best(static_cast<std::size_t>(n + 1), std::numeric_limits<double>::infinity());
  std::vector<int> from(static_cast<std::size_t>(n + 1), 0);
  best[0] = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(best[i])) continue;
    const int a = first + i;
    const double cut = (i > 0 && m.subspace[a - 1] == m.subspace[a]) ? kInsideSubspaceCut : 0.0;
    for (int j = i + 1; j <= n; ++j) {
      if (j > i + 1 && m.pass_s[first + j - 1] - m.pass_s[a] > cap_s) break;  // longer runs only take longer
      const double e = m.estimate(a, first + j, m.nearest_drone(a, first + j));
      if (e > cap_s && j > i + 1) continue;
      if (best[i] + e + cut < best[j]) {
        best[j] = best[i] + e + cut;
        from[j] = i;
      }
    }
  }
  std::vector<Piece> out;
  for (int j = n; j > 0; j = from[j]) {
    Piece p{first + from[j], first + j, 0, 0.0};
    p.drone = m.nearest_drone(p.first, p.last);
    p.estimate_s = m.estimate(p.first, p.last, p.drone);
    out.push_back(p);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

// Longest first, each to the drone that is free first (LPT); one home: any drone. With one home
// per drone a piece keeps the drone it was estimated for. Returns the estimated makespan.
// A drone's next piece starts `swap_s` after its landing.
double assign(std::vector<Piece>& pieces, int drones, bool one_home, const std::vector<double>& duration_s,
              double swap_s) {
  std::vector<double> busy(static_cast<std::size_t>(drones), 0.0);
  std::vector<std::size_t> order(pieces.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return duration_s[a] > duration_s[b]; });
  for (const std::size_t i : order) {
    if (one_home) pieces[i].drone = static_cast<int>(std::min_element(busy.begin(), busy.end()) - busy.begin());
    busy[pieces[i].drone] += (busy[pieces[i].drone] > 0.0 ? swap_s : 0.0) + duration_s[i];
  }
  return *std::max_element(busy.begin(), busy.end());
}

std::vector<double> estimates_of(const std::vector<Piece>& pieces) {
  std::vector<double> out;
  for (const Piece& p : pieces) out.push_back(p.estimate_s);
  return out;
}

struct Split {
  std::vector<Piece> pieces;
  double makespan_s = std::numeric_limits<double>::infinity(), total_s = 0.0;  // estimated
  bool better_than(const Split& o) const {
    return makespan_s < o.makespan_s - 1e-9 || (makespan_s < o.makespan_s + 1e-9 && total_s < o.total_s);
  }
};

Split scored(std::vector<Piece> pieces, int drones, bool one_home, double swap_s) {
  Split s;
  const std::vector<double> e = estimates_of(pieces);
  s.makespan_s = assign(pieces, drones, one_home, e, swap_s);
  for (double x : e) s.total_s += x;
  s.pieces = std::move(pieces);
  return s;
}

// The split of one rotation: under the budget (`budget` of estimated time, 0 = none) for one
// drone; for several, the cap whose split has the shortest estimated makespan (then the smallest total).
Split split_rotation(const SplitModel& model, const PlannerConfig& config, bool one_home, double budget) {
  const SplitModel& m = model;
  const int drones = config.mission.drones;
  if (drones == 1) {
    Split s = scored(split(m, 0, m.size(), budget), 1, one_home, 0.0);
    s.makespan_s = 0.0;  // one drone: the total alone
    return s;
  }
  double lo = 0.0;
  for (int v = 0; v < m.size(); ++v) lo = std::max(lo, m.estimate(v, v + 1, m.nearest_drone(v, v + 1)));
  double hi = m.estimate(0, m.size(), 0);
  if (budget > 0.0) hi = std::min(hi, budget);
  lo = std::min(lo, hi);
  // Consecutive pieces on one drone are one sortie when that fits: it saves the legs home between.
  const auto merge_on_drones = [&](std::vector<Piece>& pieces) {
    for (std::size_t i = 0; i + 1 < pieces.size();) {
      Piece joined{pieces[i].first, pieces[i + 1].last, pieces[i].drone, 0.0};
      joined.estimate_s = m.estimate(joined.first, joined.last, joined.drone);
      if (pieces[i].drone != pieces[i + 1].drone || (budget > 0.0 && joined.estimate_s > budget)) {
        ++i;
        continue;
      }
      pieces[i] = joined;
      pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    }
  };
  Split best;
  for (int k = 0; k <= kCapSteps; ++k) {
    const double cap = lo * std::pow(hi / lo, static_cast<double>(k) / kCapSteps);
    std::vector<Piece> pieces = split(m, 0, m.size(), cap);
    assign(pieces, drones, one_home, estimates_of(pieces), config.mission.swap_s);
    merge_on_drones(pieces);
    Split s = scored(std::move(pieces), drones, one_home, config.mission.swap_s);
    if (s.better_than(best)) best = std::move(s);
  }
  return best;
}

// The best split over the rotations that begin at a subspace boundary of the closed single flight
// (and the flight's own first viewpoint); `model` becomes the rotation chosen.
std::vector<Piece> first_split(SplitModel& model, const PlannerConfig& config, bool one_home, double budget_s) {
  Split best;
  SplitModel chosen;
  for (int r = 0; r < model.size(); ++r) {
    if (r > 0 && model.subspace[r] == model.subspace[r - 1]) continue;
    SplitModel m = rotated(model, r);
    Split s = split_rotation(m, config, one_home, budget_s);
    if (s.better_than(best)) {
      best = std::move(s);
      chosen = std::move(m);
    }
  }
  model = std::move(chosen);
  return best.pieces;
}

// The piece flown: planned again from its drone's home to home over its viewpoints, optimised,
// checked, photographed.
Sortie fly(const Piece& piece, const SplitModel& model, const Plan& plan, const std::vector<Vec3>& homes,
           const std::vector<Vec3>& cloud, const SparseOccupancy& surface, const MissionModel* mission,
           const PlannerConfig& config) {
  std::vector<Viewpoint> subset;
  for (int i = piece.first; i < piece.last; ++i) subset.push_back(plan.viewpoints.viewpoints[model.order[i]]);
  PlanningStageConfig pc(config);
  pc.scene.start_m = homes[piece.drone];
  pc.planning.return_home = true;
  Sortie s;
  s.drone = piece.drone;
  s.planning = plan_coverage_path(subset, plan.decomposition.skeleton, plan.viewpoints.map, pc);
  for (Waypoint& w : s.planning.path.waypoints)
    if (w.viewpoint >= 0) {
      w.viewpoint = model.order[piece.first + w.viewpoint];
      s.viewpoints.push_back(w.viewpoint);
    }
  TrajectoryStageConfig tc(config);
  tc.scene.start_m = homes[piece.drone];
  s.trajectory = optimise_trajectory(s.planning.path, plan.viewpoints.map.inflated, cloud, tc);
  const TimedFlight flight = timed_flight(s.trajectory, s.planning.path);
  s.photos = schedule_photos(flight, surface, CaptureStageConfig(config));
  space_photos_evenly(*s.photos, flight, surface, CaptureStageConfig(config));
  if (mission) s.mission_s = mission->flight_s(s.trajectory, s.photos);
  return s;
}

// What flying a piece needs besides the piece.
struct FlyContext {
  const Plan& plan;
  const std::vector<Vec3>& homes;
  const std::vector<Vec3>& cloud;
  const SparseOccupancy& surface;
  const MissionModel* mission;  // null without a budget
  const PlannerConfig& config;
};

// The pieces of a split (in the order of `model`, the rotation chosen) and their sorties, flown
// where `done` says so.
struct Flights {
  SplitModel model;
  std::vector<Piece> pieces;
  std::vector<Sortie> flown;
  std::vector<char> done;
};

void fly_pending(Flights& f, const FlyContext& c) {
  tbb::parallel_for(std::size_t{0}, f.pieces.size(), [&](std::size_t i) {
    if (!f.done[i]) f.flown[i] = fly(f.pieces[i], f.model, c.plan, c.homes, c.cloud, c.surface, c.mission, c.config);
  });
  std::fill(f.done.begin(), f.done.end(), 1);
}

// The split estimates trajectory time; the mission flown takes longer by a share that depends on
// the sortie (its corners, photos, take-off and landing). The first split holds its estimates to
// the budget shrunk by the single flight's own share (its photos scheduled as a sortie's are, when
// it has none; `one_mission_s` its mission when already timed).
double first_cap(const FlyContext& c, double one_mission_s) {
  const double budget = c.config.mission.flight_budget_s;
  if (!c.mission) return budget;
  const Plan& plan = c.plan;
  const std::optional<PhotoSchedule> photos =
      plan.photos ? plan.photos
                  : schedule_photos(timed_flight(*plan.trajectory, plan.planning.path), c.surface, CaptureStageConfig(c.config));
  const double single_mission_s = one_mission_s > 0.0 ? one_mission_s : c.mission->flight_s(*plan.trajectory, photos);
  return budget * std::min(1.0, plan.trajectory->execution_time_s / single_mission_s) * kPriorMargin;
}

// The whole split at `cap`, flown; while some sortie overruns the budget, the whole split again
// with the cap its overrun calls for (at most kRecalibrations times), so that the cuts can move:
// splitting single sorties in two would add a round trip home each.
Flights split_and_fly(const SplitModel& unrotated, double cap, bool one_home, const FlyContext& c, int& recalibrations) {
  const double budget = c.config.mission.flight_budget_s;
  for (int round = 0;; ++round) {
    Flights f;
    f.model = unrotated;
    f.pieces = first_split(f.model, c.config, one_home, cap);
    f.flown.assign(f.pieces.size(), Sortie{});
    f.done.assign(f.pieces.size(), 0);
    fly_pending(f, c);
    // The cap that would have held each sortie over the budget to it, were its flight in
    // proportion to its estimate (a short sortie's take-off and landing weigh more: only the
    // sorties over the budget decide).
    double next_cap = cap;
    for (std::size_t i = 0; i < f.pieces.size(); ++i)
      if (budget > 0.0 && need_s(f.flown[i]) > budget)
        next_cap = std::min(next_cap, f.pieces[i].estimate_s * budget / need_s(f.flown[i]));
    if (next_cap == cap || round == kRecalibrations) return f;
    cap = next_cap * 0.99;
    ++recalibrations;
  }
}

// Each sortie still over the budget split again, on its own viewpoints, with a cap tighter by the
// share it overran, until all fit; PlanningError for a single viewpoint's sortie over it.
void resplit_over_budget(Flights& f, const FlyContext& c, int& resplits) {
  const double budget = c.config.mission.flight_budget_s;
  for (int round = 0;; ++round) {
    fly_pending(f, c);
    Flights next;
    bool changed = false;
    for (std::size_t i = 0; i < f.pieces.size(); ++i) {
      const Piece& piece = f.pieces[i];
      const double d = need_s(f.flown[i]);
      if (budget <= 0.0 || d <= budget) {
        next.pieces.push_back(piece);
        next.flown.push_back(std::move(f.flown[i]));
        next.done.push_back(1);
        continue;
      }
      if (piece.last - piece.first == 1 || round == kResplitRounds) {
        std::ostringstream m;
        m << std::fixed << std::setprecision(1) << "mission.flight_budget_s = " << budget << " s: the sortie over "
          << piece.last - piece.first << " viewpoint(s) from viewpoint " << f.model.order[piece.first] << " needs "
          << d << " s when flown (its trajectory " << f.flown[i].duration_s() << " s, its exported mission "
          << f.flown[i].mission_s << " s); raise mission.flight_budget_s";
        throw PlanningError(m.str());
      }
      const double cap = piece.estimate_s * budget / d * 0.98;
      for (Piece p : split(f.model, piece.first, piece.last, cap)) {
        p.drone = piece.drone;
        next.pieces.push_back(p);
        next.flown.emplace_back();
        next.done.push_back(0);
      }
      ++resplits;
      changed = true;
    }
    f.pieces = std::move(next.pieces);
    f.flown = std::move(next.flown);
    f.done = std::move(next.done);
    if (!changed) return;
  }
}

}  // namespace

struct MissionModel::Impl {
  KdTree tree;
  SafeSpace space;
  mission::LegClearance legs;
  mission::FollowConfig follow;
  mission::TakeoffModel takeoff;
  mission::VehicleLimits limits;

  Impl(const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config)
      : tree(cloud),
        space(map),
        legs(&tree, &space, config.scene.drone_radius_m,
             config.scene.ground() ? *config.scene.ground_z_m + config.scene.drone_radius_m
                                   : -std::numeric_limits<double>::infinity()) {
    follow.max_speed_mps = config.limits.v_max_mps;  // the export's defaults otherwise
    if (config.scene.ground()) takeoff.ground_z_m = config.scene.ground_z_m;
    limits.v_max_mps = config.limits.v_max_mps;
    limits.a_max_mps2 = config.limits.a_max_mps2;
    limits.j_max_mps3 = config.limits.j_max_mps3;
    limits.yaw_rate_max_radps = config.limits.yaw_rate_max_radps;
    limits.pitch_rate_max_radps = config.limits.pitch_rate_max_radps;
    limits.vertical_speed_mps = config.limits.v_max_mps;
  }
};

MissionModel::MissionModel(const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config)
    : impl_(std::make_unique<Impl>(cloud, map, config)) {}
MissionModel::~MissionModel() = default;

double MissionModel::flight_s(const TrajectoryResult& trajectory, const std::optional<PhotoSchedule>& photos) const {
  std::vector<mission::Photo> shots;
  if (photos)
    for (const Photo& p : photos->photos)
      shots.push_back({std::min(p.t_s, trajectory.trajectory.duration_s()), p.pose, p.viewpoint});
  mission::PhotoTriggers triggers;
  const mission::FollowPath path = mission::follow_with_camera_runs(trajectory.trajectory, shots, impl_->legs, impl_->follow,
                                                                    mission::kDefaultAimToleranceDeg, triggers);
  return mission::estimate_follow_flight(path, impl_->takeoff, impl_->limits).total_s();
}

void check_homes(const VoxelMap& map, const PlannerConfig& config, const Vec3& input_offset_m) {
  std::vector<std::pair<Vec3, std::string>> homes;
  if (config.mission.home_m) homes.emplace_back(*config.mission.home_m, "mission.home_m");
  for (std::size_t k = 0; k < config.mission.homes_m.size(); ++k) {
    const auto& h = config.mission.homes_m[k];
    homes.emplace_back(Vec3(h[0], h[1], h[2]), "mission.homes_m[" + std::to_string(k) + "]");
  }
  if (homes.empty()) return;  // scene.start_m: the planner checks it
  const SafeSpace space(map, config.scene.flight_floor_m());
  for (const auto& [home, field] : homes)
    if (space.blocked(home))
      throw PlanningError(field + " = " + position_text(home + input_offset_m) +
                          " lies inside the structure or within the drone radius of its surface; set " + field +
                          " to a take-off point in the open, outside the structure");
}

bool fits_one_flight(double flight_s, const PlannerConfig& config) {
  return config.mission.drones == 1 && flight_s <= config.mission.flight_budget_s;
}

Vec3 mission_home(const PlannerConfig& config, int drone) { return homes_of(config).at(static_cast<std::size_t>(drone)); }

double rest_to_rest_s(double length_m, const LimitsConfig& limits) {
  const double a = limits.a_max_mps2, j = limits.j_max_mps3;
  // Speeding up from rest to v: time and distance (an S-curve; mean speed v / 2).
  const auto up = [&](double v) { return v * j >= a * a ? v / a + a / j : 2.0 * std::sqrt(v / j); };
  const auto up_distance = [&](double v) { return 0.5 * v * up(v); };
  const double v_max = limits.v_max_mps;
  if (length_m <= 0.0) return 0.0;
  if (2.0 * up_distance(v_max) <= length_m) return 2.0 * up(v_max) + (length_m - 2.0 * up_distance(v_max)) / v_max;
  double lo = 0.0, hi = v_max;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (2.0 * up_distance(mid) < length_m ? lo : hi) = mid;
  }
  return 2.0 * up(0.5 * (lo + hi));
}

void check_flight_budget(const std::vector<Viewpoint>& viewpoints, const PlannerConfig& config,
                         const Vec3& input_offset_m) {
  const double budget = config.mission.flight_budget_s;
  if (budget <= 0.0 || viewpoints.empty()) return;
  const std::vector<Vec3> homes = homes_of(config);
  int worst = 0;
  double worst_s = 0.0;
  for (std::size_t v = 0; v < viewpoints.size(); ++v) {
    double need = std::numeric_limits<double>::infinity();
    for (const Vec3& h : homes)
      need = std::min(need, 2.0 * rest_to_rest_s((viewpoints[v].pose.position - h).norm(), config.limits));
    if (need > worst_s) {
      worst_s = need;
      worst = static_cast<int>(v);
    }
  }
  if (worst_s <= budget) return;
  std::ostringstream m;
  m << std::fixed << std::setprecision(1) << "mission.flight_budget_s = " << budget
    << " s is shorter than the round trip from home to the farthest viewpoint, at "
    << position_text(viewpoints[worst].pose.position + input_offset_m) << " (subspace " << viewpoints[worst].subspace
    << "), which needs at least " << worst_s
    << " s (straight there and back at the limits); raise mission.flight_budget_s to at least that, or move "
       "the home (mission.home_m) closer";
  throw ConfigError({m.str()});
}

SortiePlan plan_sorties(const Plan& plan, const std::vector<Vec3>& cloud, const PlannerConfig& config) {
  const auto t0 = Clock::now();
  if (!plan.trajectory) throw PlanningError("sorties need the single flight's trajectory (run the trajectory stage)");
  SortiePlan out;
  out.homes_m = homes_of(config);
  out.one_flight_s = plan.trajectory->execution_time_s;
  out.single_flight_ms = plan.trajectory->time_ms + plan.trajectory->check_ms;
  const double budget = config.mission.flight_budget_s;
  const int drones = config.mission.drones;
  const bool one_home = config.mission.homes_m.empty();
  // With a budget, each sortie's mission as exported must fit it, not only its trajectory.
  std::optional<MissionModel> mission;
  if (budget > 0.0) mission.emplace(cloud, plan.viewpoints.map, config);
  double one_mission_s = 0.0;
  bool one_flight = fits_one_flight(out.one_flight_s, config);
  if (one_flight) {
    one_mission_s = mission->flight_s(*plan.trajectory, plan.photos);
    one_flight = one_mission_s <= budget * (1.0 - kMissionMargin);
  }

  if (one_flight) {  // the single flight is the one sortie
    Sortie s;
    s.mission_s = one_mission_s;
    s.planning = plan.planning;
    s.trajectory = *plan.trajectory;
    s.photos = plan.photos;
    for (const Waypoint& w : plan.planning.path.waypoints)
      if (w.viewpoint >= 0) s.viewpoints.push_back(w.viewpoint);
    out.sorties.push_back(std::move(s));
  } else {
    const SplitModel unrotated = split_model(plan, out.homes_m, config);
    out.model_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const SparseOccupancy surface = SparseOccupancy::of_points(cloud, *config.scene.map_resolution_m);
    const FlyContext ctx{plan, out.homes_m, cloud, surface, mission ? &*mission : nullptr, config};
    Flights f = split_and_fly(unrotated, first_cap(ctx, one_mission_s), one_home, ctx, out.recalibrations);
    resplit_over_budget(f, ctx, out.resplits);
    std::vector<Piece>& pieces = f.pieces;
    std::vector<Sortie>& flown = f.flown;
    std::vector<double> durations;
    for (const Sortie& s : flown) durations.push_back(s.duration_s());
    assign(pieces, drones, one_home, durations, config.mission.swap_s);
    // By drone, then in the single flight's order: a crew flies each drone's list in turn.
    std::vector<std::size_t> order(pieces.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return pieces[a].drone != pieces[b].drone ? pieces[a].drone < pieces[b].drone : pieces[a].first < pieces[b].first;
    });
    for (const std::size_t i : order) {
      flown[i].drone = pieces[i].drone;
      out.sorties.push_back(std::move(flown[i]));
    }
  }

  std::vector<const Trajectory*> flights;
  std::vector<int> drone_of;
  for (const Sortie& s : out.sorties) {
    flights.push_back(&s.trajectory.trajectory);
    drone_of.push_back(s.drone);
    out.total_flight_s += s.duration_s();
  }
  const DroneSchedule schedule =
      separate_drones(flights, drone_of, config.mission.separation_m, config.mission.swap_s);
  for (std::size_t i = 0; i < out.sorties.size(); ++i) out.sorties[i].start_s = schedule.start_s[i];
  out.makespan_s = schedule.makespan_s;
  out.min_separation_m = schedule.min_separation_m;
  out.min_separation_t_s = schedule.min_separation_t_s;
  out.waits_s = schedule.waits_s;
  out.lower_bound_sorties = budget > 0.0 ? static_cast<int>(std::ceil(out.one_flight_s / budget - 1e-9)) : 1;
  out.lower_bound_s = out.one_flight_s / drones;
  out.gap = (drones == 1 ? out.total_flight_s : out.makespan_s) / out.lower_bound_s - 1.0;
  out.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

}  // namespace fcplan
