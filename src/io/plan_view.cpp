#include "fcplan/io/plan_view.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "fcplan/eval/coverage_model.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/eval/photo_views.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/pipeline/scene_defaults.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/decomposition_file.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/sortie_files.hpp"

namespace fcplan::io {
namespace fs = std::filesystem;
using json = nlohmann::json;

void add_visibility(ViewData& data, const PlannerConfig& config_in) {
  if (data.points.empty()) return;
  EvalStageConfig config(config_in);
  fit_eval_to_scene(config.eval, bounds_of(data.points));
  const auto first_seen = [&](const std::vector<ViewData::Sample>& samples) {
    std::vector<TimedPose> poses;
    poses.reserve(samples.size());
    for (const auto& s : samples) poses.push_back({s.t_s, s.pose});
    return eval::first_seen_times(data.points, poses, config);
  };
  if (!data.trajectory.empty()) data.first_seen_s = first_seen(data.trajectory);
  // Sorties: each drone's camera shoots on its own clock, so each sortie is sampled on its own and
  // a point counts as seen at the earliest of them.
  for (const ViewData::Sortie& s : data.sorties) {
    if (s.trajectory.empty()) continue;
    const std::vector<double> seen = first_seen(s.trajectory);
    if (data.first_seen_s.empty()) data.first_seen_s = seen;
    else
      for (std::size_t i = 0; i < seen.size(); ++i) data.first_seen_s[i] = std::min(data.first_seen_s[i], seen[i]);
  }
  if (data.viewpoints.empty() && data.photos.empty()) return;
  const eval::CoverageModel model(data.points, config.camera, *config.eval.voxel_m);
  for (auto& v : data.viewpoints) v.seen_points = static_cast<int>(model.visible_from(v.pose).size());
  // Past kMaxCapturePoints the per-point views would cost ~100 bytes a point (eval/photo_views.hpp):
  // the page then has no photo colouring, and says so.
  if (!data.photos.empty() && data.points.size() <= eval::kMaxCapturePoints) {
    std::vector<Pose> poses;
    poses.reserve(data.photos.size());
    for (const TimedPose& p : data.photos) poses.push_back(p.pose);
    data.photo_views = eval::photo_views(model, poses, {}).count;
  }
}

json report_figures(const json& report) {
  json out = json::object();
  for (const char* key : {"counts", "timings_ms", "metrics", "input", "fcplan_version", "seed"})
    if (report.is_object() && report.contains(key)) out[key] = report.at(key);
  return out;
}

json mission_figures(const json& check) {
  json out = {{"mode", check.value("mode", "")}, {"exports", json::array()}};
  if (!check.contains("exports") || !check["exports"].is_array()) return out;
  for (const auto& e : check["exports"])
    if (e.is_object() && e.contains("estimated_flight_s"))
      out["exports"].push_back({{"format", e.value("format", "")},
                                {"estimated_flight_s", e["estimated_flight_s"]},
                                {"items", e.value("items", 0)}});
  return out;
}

json read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open; check the path");
  std::stringstream s;
  s << in.rdbuf();
  try {
    return json::parse(s.str());
  } catch (const json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
}

namespace {

std::string string_at(const json& j, const char* a, const char* b) {
  if (j.is_object() && j.contains(a) && j[a].is_object() && j[a].contains(b) && j[a][b].is_string())
    return j[a][b].get<std::string>();
  return "";
}

}  // namespace

// The cloud the plan was made for: --cloud, else the report's input.cloud, looked up as given, then
// beside the plan folder (a relative path was relative to where `fcplan plan` ran).
fs::path find_cloud(const fs::path& dir, std::string cloud, const json& report) {
  const bool from_report = cloud.empty();
  if (from_report) cloud = string_at(report, "input", "cloud");
  if (cloud.empty())
    throw InputError(dir.string() + ": report.json names no input.cloud; give the plan's cloud with --cloud FILE");
  const fs::path p(cloud);
  if (p.is_relative() && !fs::exists(p)) {
    for (const fs::path& base : {dir, dir.parent_path()})
      if (fs::exists(base / p)) return base / p;
  }
  if (from_report && !fs::exists(p))
    throw InputError(p.string() + ": the plan's cloud (report.json input.cloud) is not there any more; give it with "
                     "--cloud FILE");
  return p;
}

namespace {

// Each cloud point's subspace: the decomposition's own list when it is of this cloud, else the
// branch of the nearest skeleton vertex (for an evaluation cloud that is not the input cloud).
std::vector<int> subspaces_for(const std::vector<Vec3>& points, const DecompositionFile& dec,
                               const std::vector<int>& vertex_branch, std::vector<std::string>& notes) {
  if (dec.subspace_of_point.size() == points.size()) return dec.subspace_of_point;
  std::vector<Vec3> vertices;
  std::vector<int> branch;
  for (std::size_t v = 0; v < vertex_branch.size(); ++v)
    if (vertex_branch[v] >= 0) {
      vertices.push_back(dec.skeleton.vertices[v]);
      branch.push_back(vertex_branch[v]);
    }
  if (vertices.empty()) return {};
  notes.push_back("decomposition.json is of a cloud of " + std::to_string(dec.subspace_of_point.size()) +
                  " points, not this one of " + std::to_string(points.size()) +
                  ": each point takes the subspace of its nearest skeleton vertex");
  const KdTree tree(vertices);
  std::vector<int> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = branch[tree.nearest(points[i]).index];
  return out;
}

// sorties.json's field `key` of sortie entry `k`: a number at least `min` (an integer when asked).
double sortie_field(const json& entry, std::size_t k, const char* key, double min, bool integer,
                    const fs::path& file) {
  const json* v = entry.is_object() && entry.contains(key) ? &entry[key] : nullptr;
  const bool ok = v && (integer ? v->is_number_integer() : v->is_number()) && v->get<double>() >= min;
  if (!ok)
    throw InputError(file.string() + ": sorties[" + std::to_string(k) + "]." + key + " is " +
                     (v ? v->dump() : std::string("missing")) + ", expected " +
                     (integer ? "an integer" : "a number") + " of at least " + std::to_string(static_cast<int>(min)) +
                     "; this is not the sorties.json `fcplan plan` writes: re-plan");
  return v->get<double>();
}

// A plan of several sorties: each one's trajectory.csv (and photos.csv) from sorties/NN/, on the
// mission's timeline (shifted by its start_s), into the local frame.
void read_sorties(const fs::path& dir, const Vec3& offset, ViewData& d) {
  const fs::path file = dir / "sorties.json";
  const json sj = read_json(file);
  if (!sj.is_object() || !sj.contains("sorties") || !sj["sorties"].is_array())
    throw InputError(file.string() + ": no \"sorties\" list; this is not the sorties.json `fcplan plan` writes: re-plan");
  const json& list = sj["sorties"];
  for (std::size_t k = 0; k < list.size(); ++k) {
    ViewData::Sortie s;
    s.id = static_cast<int>(sortie_field(list[k], k, "id", 1, true, file));
    s.drone = static_cast<int>(sortie_field(list[k], k, "drone", 1, true, file));
    s.start_s = sortie_field(list[k], k, "start_s", 0, false, file);
    s.duration_s = sortie_field(list[k], k, "duration_s", 0, false, file);
    const fs::path sub = dir / "sorties" / sortie_dir_name(s.id);
    if (!fs::exists(sub / "trajectory.csv"))
      throw InputError((sub / "trajectory.csv").string() + ": missing, but " + file.string() + " lists sortie " +
                       std::to_string(s.id) + "; re-plan");
    for (const auto& r : read_trajectory_csv((sub / "trajectory.csv").string())) {
      Pose p = r.pose;
      p.position -= offset;
      s.trajectory.push_back({r.t_s + s.start_s, p, r.velocity_mps.norm()});
    }
    if (fs::exists(sub / "photos.csv"))
      for (const PhotoRow& r : read_photos_csv((sub / "photos.csv").string())) {
        Pose p = r.pose;
        p.position -= offset;
        d.photos.push_back({r.t_s + s.start_s, p});
      }
    d.sorties.push_back(std::move(s));
  }
  std::stable_sort(d.photos.begin(), d.photos.end(), [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
}

}  // namespace

PlanFolderView read_plan_view(const fs::path& dir, std::string cloud_path, const PlannerConfig& config) {
  PlanFolderView out;
  ViewData& d = out.data;
  auto missing = [&](const char* file) { out.notes.push_back(std::string(file) + " is not in the plan folder: not shown"); };

  json report = json::object();
  if (fs::exists(dir / "report.json")) report = read_json(dir / "report.json");
  else missing("report.json");
  d.report = report_figures(report);
  if (fs::exists(dir / "mission_check.json")) d.report["mission"] = mission_figures(read_json(dir / "mission_check.json"));

  const fs::path cloud_file = find_cloud(dir, std::move(cloud_path), report);
  CloudReadResult cloud = read_cloud(cloud_file.string());
  for (const auto& w : cloud.warnings) out.notes.push_back(cloud_file.string() + ": " + w);
  d.points = std::move(cloud.cloud.points);
  const Vec3 offset = cloud.cloud.offset_m;  // plan files are in the input frame; the page is local
  out.offset_m = offset;

  const std::string name = string_at(report, "input", "name");
  d.title = !name.empty() ? name : fs::absolute(dir).lexically_normal().filename().string();
  d.subtitle = cloud_file.filename().string() + " \u00b7 " + std::to_string(d.points.size()) + " points";
  d.set_camera(config.camera);

  if (fs::exists(dir / "viewpoints.csv")) {
    for (auto& r : read_viewpoints_csv((dir / "viewpoints.csv").string())) {
      r.pose.position -= offset;
      d.viewpoints.push_back({r.pose, r.subspace, -1});
    }
  } else {
    missing("viewpoints.csv");
  }
  if (fs::exists(dir / "path.csv")) {
    d.path = read_path_csv((dir / "path.csv").string());
    for (auto& w : d.path) w.pose.position -= offset;
  } else {
    missing("path.csv");
  }
  if (fs::exists(dir / "trajectory.csv")) {
    for (const auto& s : read_trajectory_csv((dir / "trajectory.csv").string())) {
      Pose p = s.pose;
      p.position -= offset;
      d.trajectory.push_back({s.t_s, p, s.velocity_mps.norm()});
    }
  } else if (fs::exists(dir / "sorties.json")) {
    read_sorties(dir, offset, d);
  } else {
    missing("trajectory.csv");
  }
  if (fs::exists(dir / "photos.csv")) {
    for (const PhotoRow& r : read_photos_csv((dir / "photos.csv").string())) {
      Pose p = r.pose;
      p.position -= offset;
      d.photos.push_back({r.t_s, p});
    }
  } else if (d.sorties.empty()) {  // a plan of sorties has them in sorties/NN/
    missing("photos.csv");
  }
  if (fs::exists(dir / "unseen.csv")) {
    const std::vector<UnseenRow> rows = read_unseen_csv((dir / "unseen.csv").string());
    d.unseen_reason.assign(d.points.size(), UnseenReasons::kSeen);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const UnseenRow& r = rows[k];
      if (r.point >= d.points.size() || (r.position - offset - d.points[r.point]).norm() > 1e-3) {
        out.notes.push_back("unseen.csv row " + std::to_string(k + 2) + " names a point that is not the cloud's point " +
                            std::to_string(r.point) + " (evaluated on another cloud?): the reasons are not shown");
        d.unseen_reason.clear();
        break;
      }
      d.unseen_reason[r.point] = static_cast<std::uint8_t>(r.reason);
    }
  }
  if (fs::exists(dir / "decomposition.json")) {
    const DecompositionFile dec = read_decomposition_json(dir / "decomposition.json");
    d.set_skeleton(dec.skeleton);
    d.point_subspace = subspaces_for(d.points, dec, d.vertex_branch, out.notes);
  } else {
    missing("decomposition.json (skeleton and subspaces)");
  }
  if (!config.airspace.empty() && config.scene.start_m) {
    Airspace local = config.airspace;  // the plan's config.yaml: the input frame
    local.translate(-offset);
    d.set_airspace(local, config.scene.start_m->z() - offset.z(), report);
  }
  add_visibility(d, config);
  return out;
}

}  // namespace fcplan::io
