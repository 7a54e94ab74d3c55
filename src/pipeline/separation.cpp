// separate_drones: take-off delays that keep drones in the air apart (sorties.hpp).
#include <algorithm>
#include <cmath>

#include "fcplan/pipeline/sorties.hpp"

namespace fcplan {
namespace {

struct Placed {
  long start = 0;              // in samples of kSeparationDt
  std::vector<Vec3> position;  // every kSeparationDt from take-off to landing
  int drone = 0;
};

// The first sample of `flight` starting at `start` closer than `separation_m` to another drone's
// flight in the air then, or -1; `nearest` gets the smallest distance seen (and its sample).
long first_conflict(const Placed& flight, long start, const std::vector<Placed>& placed, double separation_m,
                    double& nearest, long& nearest_at) {
  nearest = std::numeric_limits<double>::infinity();
  const long n = static_cast<long>(flight.position.size());
  for (const Placed& other : placed) {
    if (other.drone == flight.drone) continue;
    const long from = std::max(start, other.start), to = std::min(start + n, other.start + static_cast<long>(other.position.size()));
    for (long t = from; t < to; ++t) {
      const double d = (flight.position[t - start] - other.position[t - other.start]).norm();
      if (d < nearest) {
        nearest = d;
        nearest_at = t;
      }
      if (d < separation_m) return t;
    }
  }
  return -1;
}

}  // namespace

DroneSchedule separate_drones(const std::vector<const Trajectory*>& flights, const std::vector<int>& drone_of,
                              double separation_m, double swap_s) {
  DroneSchedule out;
  out.start_s.assign(flights.size(), 0.0);
  std::vector<Placed> placed;
  std::vector<long> free_at;  // per drone: the sample at which it has landed
  std::vector<char> is_placed(flights.size(), 0);
  for (std::size_t k = 0; k < flights.size(); ++k) {
    // The next flight: of the drones' first unplaced flights, the one whose drone is free first.
    std::size_t pick = flights.size();
    long pick_free = 0;
    for (std::size_t i = 0; i < flights.size(); ++i) {
      if (is_placed[i]) continue;
      bool first_of_drone = true;
      for (std::size_t j = 0; j < i; ++j) first_of_drone &= is_placed[j] || drone_of[j] != drone_of[i];
      if (!first_of_drone) continue;
      const auto d = static_cast<std::size_t>(drone_of[i]);
      if (free_at.size() <= d) free_at.resize(d + 1, 0);
      if (pick == flights.size() || free_at[d] < pick_free) {
        pick = i;
        pick_free = free_at[d];
      }
    }
    Placed f;
    f.drone = drone_of[pick];
    for (const TrajectoryState& st : flights[pick]->sample_every(kSeparationDt)) f.position.push_back(st.position);
    long start = pick_free, latest = pick_free;
    for (const Placed& p : placed) latest = std::max(latest, p.start + static_cast<long>(p.position.size()));
    double nearest = 0.0;
    long nearest_at = 0;
    // Delay the take-off sample by sample until no sample conflicts; past every other landing none can.
    while (start <= latest && first_conflict(f, start, placed, separation_m, nearest, nearest_at) >= 0) ++start;
    first_conflict(f, start, placed, separation_m, nearest, nearest_at);
    if (nearest < out.min_separation_m) {
      out.min_separation_m = nearest;
      out.min_separation_t_s = static_cast<double>(nearest_at) * kSeparationDt;
    }
    out.waits_s += static_cast<double>(start - pick_free) * kSeparationDt;
    out.start_s[pick] = static_cast<double>(start) * kSeparationDt;
    const double end_s = out.start_s[pick] + flights[pick]->duration_s();
    out.makespan_s = std::max(out.makespan_s, end_s);
    // The drone's next take-off: after its battery swap on the ground.
    free_at[static_cast<std::size_t>(f.drone)] = static_cast<long>(std::ceil((end_s + swap_s) / kSeparationDt - 1e-9));
    f.start = start;
    placed.push_back(std::move(f));
    is_placed[pick] = 1;
  }
  return out;
}

}  // namespace fcplan
