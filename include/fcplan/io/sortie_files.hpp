// A flight's files (path.csv, trajectory.csv, trajectory_pieces.json, photos.csv), written for the
// whole plan at the top of a plan folder and for each sortie in sorties/NN/, and sorties.json
// (issue 22): {"sorties": [{"id", "drone", "start_s", "duration_s", "viewpoints", "length_m",
// "battery_share"}, ...], "makespan_s", "total_flight_s", "lower_bound_s", ...}.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "fcplan/pipeline/frame.hpp"
#include "fcplan/pipeline/pipeline.hpp"

namespace fcplan::io {

// Writes the flight's files into `dir` (which exists), positions moved into the input frame;
// the trajectory's and photos' files only when given.
void write_flight_files(const std::filesystem::path& dir, const CoveragePath& path, const TrajectoryResult* trajectory,
                        const PhotoSchedule* photos, const LocalFrame& frame);

// The sortie folder's name: "01", "02", ... (the id, two digits at least).
std::string sortie_dir_name(int id);

// sorties.json. `config` is the run's (mission.flight_budget_s for the battery shares).
nlohmann::json sorties_json(const SortiePlan& sorties, const PlannerConfig& config, const LocalFrame& frame);

// sorties/NN/ for each sortie and sorties.json, under `dir`.
void write_sorties(const std::filesystem::path& dir, const SortiePlan& sorties, const PlannerConfig& config,
                   const LocalFrame& frame);

}  // namespace fcplan::io
