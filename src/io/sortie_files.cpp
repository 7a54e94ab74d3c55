#include "fcplan/io/sortie_files.hpp"

#include <cmath>
#include <cstdio>

#include "fcplan/io/output_dir.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/trajectory_files.hpp"

namespace fcplan::io {

using nlohmann::json;

void write_flight_files(const std::filesystem::path& dir, const CoveragePath& path, const TrajectoryResult* trajectory,
                        const PhotoSchedule* photos, const LocalFrame& frame) {
  std::vector<Waypoint> w = path.waypoints;
  for (auto& p : w) p.pose = frame.to_input(p.pose);
  write_path_csv((dir / "path.csv").string(), w);
  if (trajectory) {
    auto samples = trajectory_csv_samples(trajectory->samples);
    for (auto& smp : samples) smp.pose = frame.to_input(smp.pose);
    write_trajectory_csv((dir / "trajectory.csv").string(), samples);
    write_trajectory_pieces_json(dir / "trajectory_pieces.json", trajectory->trajectory);
  }
  if (photos) {
    std::vector<PhotoRow> rows;
    for (const Photo& p : photos->photos) rows.push_back({p.t_s, frame.to_input(p.pose), p.viewpoint});
    write_photos_csv((dir / "photos.csv").string(), rows);
  }
}

std::string sortie_dir_name(int id) {
  char name[16];
  std::snprintf(name, sizeof name, "%02d", id);
  return name;
}

json sorties_json(const SortiePlan& sp, const PlannerConfig& config, const LocalFrame& frame) {
  const double budget = config.mission.flight_budget_s;
  json list = json::array();
  for (std::size_t i = 0; i < sp.sorties.size(); ++i) {
    const Sortie& s = sp.sorties[i];
    list.push_back({{"id", static_cast<int>(i) + 1},
                    {"drone", s.drone + 1},
                    {"start_s", s.start_s},
                    {"duration_s", s.duration_s()},
                    {"mission_estimate_s", s.mission_s > 0.0 ? json(s.mission_s) : json(nullptr)},
                    {"viewpoints", s.viewpoints.size()},
                    {"length_m", s.trajectory.length_m},
                    {"battery_share", budget > 0.0 ? json(s.battery_s() / budget) : json(nullptr)},
                    {"violations", s.trajectory.violations}});
  }
  json homes = json::array();
  for (const Vec3& h : sp.homes_m) {
    const Vec3 p = frame.to_input(h);
    homes.push_back({p.x(), p.y(), p.z()});
  }
  const bool apart = std::isfinite(sp.min_separation_m);
  return {{"sorties", list},
          {"makespan_s", sp.makespan_s},
          {"total_flight_s", sp.total_flight_s},
          {"lower_bound_s", sp.lower_bound_s},
          {"lower_bound_sorties", sp.lower_bound_sorties},
          {"gap", sp.gap},
          {"one_flight_s", sp.one_flight_s},
          {"flight_budget_s", budget > 0.0 ? json(budget) : json(nullptr)},
          {"drones", sp.homes_m.size()},
          {"homes_m", homes},
          {"separation_m", config.mission.separation_m},
          {"swap_s", config.mission.swap_s},
          {"min_separation_m", apart ? json(sp.min_separation_m) : json(nullptr)},
          {"min_separation_t_s", apart ? json(sp.min_separation_t_s) : json(nullptr)},
          {"waits_s", sp.waits_s},
          {"recalibrations", sp.recalibrations},
          {"resplits", sp.resplits}};
}

void write_sorties(const std::filesystem::path& dir, const SortiePlan& sp, const PlannerConfig& config,
                   const LocalFrame& frame) {
  for (std::size_t i = 0; i < sp.sorties.size(); ++i) {
    const Sortie& s = sp.sorties[i];
    const std::filesystem::path d = dir / "sorties" / sortie_dir_name(static_cast<int>(i) + 1);
    std::filesystem::create_directories(d);
    write_flight_files(d, s.planning.path, &s.trajectory, s.photos ? &*s.photos : nullptr, frame);
  }
  write_text_file(dir / "sorties.json", sorties_json(sp, config, frame).dump(1) + "\n");
}

}  // namespace fcplan::io
