// The plan folder (README "A plan folder holds ..."): every file of a plan, written at once through
// a StagedDir, and report.json, whose one writer is plan_report(). The command line (`fcplan plan`,
// `fcplan demo`) and the Python module's Plan.write both write through write_plan_folder.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fcplan/core/types.hpp"
#include "fcplan/pipeline/plan_scene.hpp"

namespace fcplan::io {

// Where a plan's cloud came from, for report.json's "input".
struct PlanSource {
  std::string path;          // the cloud file, or "synthetic:<scene>", or "array" (Python)
  std::string name;          // the plan's title (default: the file's stem)
  bool from_file = true;     // input.cloud is the absolute path of `path`
  std::string format = "none", encoding = "none";
  std::size_t dropped = 0;   // points the reader dropped
  std::vector<std::string> warnings;
  double read_ms = 0.0;      // reading the cloud: part of the paper's computation time
  std::string eval_path;     // the evaluation cloud (empty: the input)
};

// The trajectory's violations, and with several sorties each sortie's, named by its folder
// ("sorties/02: ..."): report.json's `violations`, the reason a folder is rejected.
std::vector<std::string> plan_violations(const Plan& plan);

// report.json: inputs, the parameters used, derived values, counts, stage timings, metrics.
nlohmann::json plan_report(const ScenePlan& plan, std::size_t points, const PlanSource& source);

// The capture figures of a set of photos (report.json `capture`, less the schedule's counts), for
// `fcplan eval --photos` to print the same keys.
nlohmann::json capture_metrics_json(const eval::CaptureMetrics& metrics);

struct PlanFolderOptions {
  bool view = true;                          // write view.html
  std::vector<std::filesystem::path> inputs;  // files the run read (never inside the folder replaced)
};

struct PlanFolderResult {
  std::filesystem::path dir;            // where the folder went
  std::filesystem::path final_dir;      // out_dir, normalised
  bool rejected = false;                // the trajectory breaks a limit: written to <out>-rejected
  std::vector<std::string> violations;  // why
};

// Writes the plan folder atomically into `out_dir`, or into `<out_dir>-rejected` when the
// trajectory check found violations (a plan that breaks a limit must not replace a good one).
// `cloud` is the input cloud (local frame). Throws InputError naming a path that cannot be written.
PlanFolderResult write_plan_folder(const std::filesystem::path& out_dir, const SurfaceCloud& cloud,
                                   const ScenePlan& plan, const PlanSource& source,
                                   const PlanFolderOptions& options = {});

}  // namespace fcplan::io
