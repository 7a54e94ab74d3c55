// Sorties and fleets (issue 22): the plan split into flights that each fit a battery
// (mission.flight_budget_s) and assigned to several drones (mission.drones), on the values the
// pipeline already has. Values in, a SortiePlan out; no I/O.
//   1. the single closed flight's viewpoint order (subspace by subspace, paper VI) and the times at
//      which its trajectory passes each viewpoint;
//   2. the split: the cuts of that order into sorties home -> a run of viewpoints -> home that
//      minimise the summed estimated flight time under a cap (dynamic programming over the cut
//      positions, exact for the order), a cut inside a subspace costing kInsideSubspaceCut more than
//      one between subspaces, so that subspaces stay whole wherever that costs little;
//      with several drones, the cap that minimises the estimated makespan;
//   3. each sortie planned again from home to home by the hierarchical planner on its viewpoints,
//      its trajectory optimised and checked, and its follow-mode mission timed as `fcplan export`
//      makes it (MissionModel), the first split's cap being the budget shrunk by the single
//      flight's own share of mission over trajectory; while a sortie's trajectory or mission
//      exceeds the budget, the whole split again with the cap its overrun calls for (at most
//      kRecalibrations times), then a sortie still over it split again with a tighter cap;
//   4. the sorties assigned to the drones (longest first to the drone that finishes first), each
//      drone's next take-off mission.swap_s after its landing (the battery swap), and each sortie's
//      take-off delayed until it keeps mission.separation_m from every drone in the air at every
//      0.1 s sample (separate_drones).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "fcplan/capture/photos.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/planning/planner.hpp"
#include "fcplan/trajectory/optimise.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan {

struct Plan;

// The extra cost (s) of a cut between two viewpoints of the same subspace: the split prefers the
// subspace boundaries unless cutting a subspace saves more than this.
inline constexpr double kInsideSubspaceCut = 5.0;
// The sampling step of the separation check (s).
inline constexpr double kSeparationDt = 0.1;

struct Sortie {
  int drone = 0;                 // 0-based
  double start_s = 0.0;          // take-off, from the moment the first drone takes off
  std::vector<int> viewpoints;   // indices into Plan::viewpoints, in the order flown
  PlanningResult planning;       // path viewpoint indices refer to Plan::viewpoints
  TrajectoryResult trajectory;   // from home (t = 0) to home
  std::optional<PhotoSchedule> photos;
  // The follow-mode mission `fcplan export` makes of it, estimated (MissionModel; 0 without a
  // budget): the flight that must fit the battery, take-off and landing included.
  double mission_s = 0.0;
  double duration_s() const { return trajectory.execution_time_s; }
  // What the battery must hold: the longer of the trajectory and its mission.
  double battery_s() const { return std::max(duration_s(), mission_s); }
};

struct SortiePlan {
  std::vector<Sortie> sorties;       // by drone, then in the order each drone flies them
  std::vector<Vec3> homes_m;         // per drone (local frame)
  double one_flight_s = 0.0;         // the single closed flight's execution time
  double total_flight_s = 0.0;       // sum of the sorties' durations
  double makespan_s = 0.0;           // when the last drone lands, mission.swap_s between a drone's sorties included
  // The lower bound: with a budget, the single flight cut into pieces of the budget with nothing
  // added, ceil(one_flight_s / B) sorties; the time bound is the single flight divided among the
  // drones (one_flight_s / K, or one_flight_s for one drone).
  double lower_bound_s = 0.0;
  int lower_bound_sorties = 1;
  double gap = 0.0;                  // (makespan_s, or total_flight_s for one drone) / lower_bound_s - 1
  double min_separation_m = std::numeric_limits<double>::infinity();  // over drones in the air at once
  double min_separation_t_s = 0.0;
  double waits_s = 0.0;              // take-off delays added for separation, summed
  int recalibrations = 0;            // whole splits again, with a tighter cap, because a sortie exceeded B
  int resplits = 0;                  // sorties split again because their checked flight exceeded B
  double time_ms = 0.0;               // the split, the sorties' planning, trajectories, photos, schedule
  double model_ms = 0.0;              // of time_ms: the estimates the split works on (the home legs)
  double single_flight_ms = 0.0;      // the single flight's trajectory and its checks, which the split needs
};

// Refuses, before planning, a budget shorter than the round trip from the nearest home to the
// farthest viewpoint (at least a straight flight there and back at the limits): ConfigError naming
// the viewpoint (its position shifted by `input_offset_m`, the input frame) and the time it needs.
void check_flight_budget(const std::vector<Viewpoint>& viewpoints, const PlannerConfig& config,
                         const Vec3& input_offset_m = Vec3::Zero());

// Whether a single flight of `flight_s` may be the plan's one sortie (one drone, within the
// budget); plan_sorties then checks its mission too.
bool fits_one_flight(double flight_s, const PlannerConfig& config);

// What `fcplan export` makes of a flight with its defaults (follow mode, legs within 0.2 m of the
// trajectory, acceptance radius 2 m, 1 m at a photo, take-off 2.5 m above home, the plan's limits),
// timed by the vehicle model: the flight the battery must hold (mission::estimate_follow_flight).
// `cloud` and `map` test the legs as the export does.
class MissionModel {
 public:
  MissionModel(const std::vector<Vec3>& cloud, const VoxelMap& map, const PlannerConfig& config);
  ~MissionModel();
  double flight_s(const TrajectoryResult& trajectory, const std::optional<PhotoSchedule>& photos) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The sorties of `plan` (its planning and trajectory the single flight, closed, from the home;
// its viewpoints in flight order; its photos when that flight fits, fits_one_flight). `cloud` for the clearance check and the photos.
SortiePlan plan_sorties(const Plan& plan, const std::vector<Vec3>& cloud, const PlannerConfig& config);

// Refuses, before planning, a mission home (mission.home_m, mission.homes_m) inside the structure
// or within the drone radius of it: PlanningError naming the field and its position (shifted by
// `input_offset_m`).
void check_homes(const VoxelMap& map, const PlannerConfig& config, const Vec3& input_offset_m = Vec3::Zero());

// Drone `drone`'s home: mission.homes_m[drone], else mission.home_m, else scene.start_m.
Vec3 mission_home(const PlannerConfig& config, int drone = 0);

// The shortest time for a straight flight of `length_m` from rest to rest at the limits (jerk-limited).
double rest_to_rest_s(double length_m, const LimitsConfig& limits);

// Separation (issue 22): each drone flies its flights one after another, `swap_s` on the ground
// between two of them (the battery swap); each flight's take-off is delayed (in steps of
// kSeparationDt) until, at every sample, it is at least `separation_m` from every other drone in
// the air then. Flights are placed in order of their index in `flights`.
struct DroneSchedule {
  std::vector<double> start_s;       // per flight
  double min_separation_m = std::numeric_limits<double>::infinity();
  double min_separation_t_s = 0.0;
  double waits_s = 0.0;               // take-off delays for separation (the swaps not counted)
  double makespan_s = 0.0;            // the last landing, the swaps before it included
};
DroneSchedule separate_drones(const std::vector<const Trajectory*>& flights, const std::vector<int>& drone_of,
                              double separation_m, double swap_s = 0.0);

}  // namespace fcplan
