// Assembling a view.html (ViewData) from a plan: what `fcplan view` reads back from a plan folder,
// and what write_plan_folder has in memory. The library recomputes what no plan file holds: when each
// cloud point is first seen along the trajectory, and how many points each viewpoint sees.
#pragma once

#include <filesystem>
#include <string>

#include "fcplan/core/config.hpp"
#include "fcplan/io/view_html.hpp"

namespace fcplan::io {

// Fills data.first_seen_s from data.points and data.trajectory (eval::first_seen_times, the poses
// every eval.every_s), each viewpoint's seen_points (eval::CoverageModel) and, with data.photos,
// data.photo_views (eval::photo_views). Needs data.points.
void add_visibility(ViewData& data, const PlannerConfig& config);

// The report's key figures for the side panel: counts, timings_ms and metrics of report.json.
nlohmann::json report_figures(const nlohmann::json& report);
// What `fcplan export` estimated (mission_check.json): per format, the mission's flight time.
nlohmann::json mission_figures(const nlohmann::json& check);

// A JSON file (report.json); InputError naming the path when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& path);

// The cloud a plan was made for: `cloud` when given, else the report's input.cloud, looked up as
// given, then inside and beside the plan folder `dir`. InputError when the report names none.
std::filesystem::path find_cloud(const std::filesystem::path& dir, std::string cloud, const nlohmann::json& report);

struct PlanFolderView {
  ViewData data;
  Vec3 offset_m = Vec3::Zero();  // the cloud's local frame: a point of the input frame is local + offset
  std::vector<std::string> notes;  // what was missing or assumed, for the log
};

// Reads a plan folder (report.json, viewpoints.csv, path.csv, trajectory.csv, photos.csv,
// decomposition.json; each optional) and the cloud, and recomputes the visibility (eval.voxel_m unset: derived from the
// cloud). `cloud_path` empty: the report's
// input.cloud. Plan files are in the input frame; the page draws in the cloud's local frame.
PlanFolderView read_plan_view(const std::filesystem::path& dir, std::string cloud_path,
                                const PlannerConfig& config);

}  // namespace fcplan::io
