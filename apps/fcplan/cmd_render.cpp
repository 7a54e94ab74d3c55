// `fcplan render PLAN`: the photos a flight takes, rendered from the plan's camera along its
// trajectory, with a COLMAP model of their known poses and a flight log for RealityCapture and
// Metashape (issue 27). PLAN is a plan folder, or a trajectory file (trajectory.csv or the
// original FC-Planner's text format) whose camera then comes from -c/--set.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/eval/evaluate.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/io/plan_files.hpp"
#include "fcplan/io/render_files.hpp"
#include "fcplan/render/render.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "fcplan/io/plan_view.hpp"

namespace fcplan::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kDefaultEveryS = 2.0;

struct RenderFlags {
  std::string plan, cloud, mesh, photos, size, out;
  double every_s = 0.0;  // 0: not given
  std::string format = "jpg";
  int jpeg_quality = 95;
  double radius_factor = 0.8;
  double texture_m = 0.05;
  std::string colour = "texture";
};

// The plan's camera: report.json's parameters.camera (its angles, and its sensor when present),
// else the configuration's (-c, --set).
render::CameraSpec camera_of(const json& report, const CameraConfig& config) {
  render::CameraSpec spec;
  spec.hfov_deg = config.hfov();
  spec.vfov_deg = config.vfov();
  if (!report.is_object() || !report.contains("parameters") || !report["parameters"].contains("camera")) return spec;
  const json& c = report["parameters"]["camera"];
  const auto number = [&](const char* key) -> std::optional<double> {
    if (c.contains(key) && c[key].is_number()) return c[key].get<double>();
    return std::nullopt;
  };
  spec.hfov_deg = number("hfov_deg").value_or(spec.hfov_deg);
  spec.vfov_deg = number("vfov_deg").value_or(spec.vfov_deg);
  spec.sensor_width_mm = number("sensor_width_mm");
  spec.sensor_height_mm = number("sensor_height_mm");
  spec.focal_length_mm = number("focal_length_mm");
  if (auto w = number("image_width_px")) spec.image_width_px = static_cast<int>(*w);
  if (auto h = number("image_height_px")) spec.image_height_px = static_cast<int>(*h);
  return spec;
}

// The synthetic scene a plan of `fcplan demo` was made on (report.json input.path "synthetic:NAME"),
// or "" for a plan of a cloud file.
std::string synthetic_scene_of(const json& report) {
  if (!report.contains("input") || !report["input"].is_object()) return "";
  const json& in = report["input"];
  if (!in.contains("format") || in["format"] != "synthetic" || !in.contains("path") || !in["path"].is_string()) return "";
  const std::string path = in["path"].get<std::string>();
  return path.starts_with("synthetic:") ? path.substr(10) : "";
}

// "WxH" into two positive integers; InputError naming the flag otherwise.
std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw InputError("--size \"" + text + "\": expected WIDTHxHEIGHT in pixels, for example 1280x868");
  return {w, h};
}

struct PhotoSchedule {
  std::vector<Pose> poses;  // input frame
  std::string source;       // what the photos were taken from, for the log and the report
};

PhotoSchedule schedule_of(const fs::path& plan, bool plan_is_dir, const RenderFlags& f) {
  PhotoSchedule s;
  fs::path photos = f.photos;
  if (photos.empty() && f.every_s == 0.0 && plan_is_dir && fs::exists(plan / "photos.csv")) photos = plan / "photos.csv";
  if (!photos.empty()) {
    for (const io::PhotoRow& r : io::read_photos_csv(photos.string())) s.poses.push_back(r.pose);
    s.source = photos.string();
    return s;
  }
  const double every = f.every_s > 0.0 ? f.every_s : kDefaultEveryS;
  const fs::path trajectory = plan_is_dir ? plan / "trajectory.csv" : plan;
  const std::vector<TimedPose> samples = io::read_any_trajectory(trajectory.string());
  for (std::size_t i : eval::select_every(samples, every)) s.poses.push_back(samples[i].pose);
  char buf[64];
  std::snprintf(buf, sizeof buf, "every %g s along ", every);
  s.source = buf + trajectory.string();
  if (f.every_s == 0.0) s.source += plan_is_dir ? " (no photos.csv in the plan folder)" : " (the default)";
  return s;
}

// A bar on stderr, redrawn in place on a terminal, every tenth otherwise (logs stay short).
class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}
  void update(std::size_t done) {
    const double s = std::chrono::duration<double>(Clock::now() - start_).count();
    const bool tenth = done * 10 / total_ != last_ * 10 / total_;
    last_ = done;
    if (!tty_ && !tenth && done != total_) return;
    constexpr int width = 30;
    const auto filled = static_cast<int>(width * done / total_);
    std::fprintf(stderr, "%srender [%.*s%*s] %zu/%zu photos, %.1f/s%s", tty_ ? "\r" : "", filled,
                 "##############################", width - filled, "", done, total_, s > 0 ? done / s : 0.0,
                 tty_ && done != total_ ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  std::size_t total_, last_ = 0;
  bool tty_;
  Clock::time_point start_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

struct LoadedScene {
  std::optional<render::RenderScene> scene;
  Vec3 offset = Vec3::Zero();  // the local frame's (cloud_io.hpp): poses are moved into it
  fs::path file;               // or "synthetic:NAME" for a demo plan's scene
  double ms = 0.0;
};

// The scene: a mesh, or a cloud (--cloud, else the plan's input cloud, or a demo plan's synthetic
// scene) as discs.
LoadedScene load_scene(const RenderFlags& f, const fs::path& plan, bool plan_is_dir, const json& report) {
  const auto t = Clock::now();
  LoadedScene s;
  if (!f.mesh.empty()) {
    s.file = f.mesh;
    s.scene = render::RenderScene::of_mesh(io::read_mesh(f.mesh, s.offset), f.texture_m);
    s.ms = ms_since(t);
    return s;
  }
  if (f.cloud.empty() && !plan_is_dir) throw InputError(f.plan + ": a trajectory file names no cloud; give --cloud FILE or --mesh FILE");
  std::vector<Vec3> points;
  const std::string synthetic = synthetic_scene_of(report);
  if (f.cloud.empty() && !synthetic.empty()) {
    s.file = "synthetic:" + synthetic;
    points = scenes::make_scene(synthetic).points;
  } else {
    s.file = io::find_cloud(plan_is_dir ? plan : plan.parent_path(), f.cloud, report);
    io::CloudReadResult cloud = io::read_cloud(s.file.string());
    for (const auto& warning : cloud.warnings) spdlog::warn("{}: {}", s.file.string(), warning);
    s.offset = cloud.cloud.offset_m;
    points = std::move(cloud.cloud.points);
  }
  render::DiscOptions discs;
  discs.radius_factor = f.radius_factor;
  s.scene = render::RenderScene::of_discs(render::discs_from_cloud(points, discs), f.colour == "texture" ? f.texture_m : 0.0);
  s.ms = ms_since(t);
  return s;
}

fs::path output_dir_of(const RenderFlags& f, const fs::path& plan, bool plan_is_dir) {
  if (!f.out.empty()) return f.out;
  std::string base = plan.lexically_normal().string();
  while (base.size() > 1 && base.back() == '/') base.pop_back();
  return plan_is_dir ? fs::path(base + "-render") : plan.parent_path() / (plan.stem().string() + "-render");
}

int run_render(const RenderFlags& f, const ConfigFlags& flags) {
  const auto threads = flags.limit_threads();
  if (f.format != "jpg" && f.format != "png") throw InputError("--format \"" + f.format + "\": expected jpg or png");
  if (f.colour != "point" && f.colour != "texture") throw InputError("--colour \"" + f.colour + "\": expected point or texture");
  const fs::path plan(f.plan);
  const bool plan_is_dir = fs::is_directory(plan);
  const json report = plan_is_dir && fs::exists(plan / "report.json") ? io::read_json(plan / "report.json") : json::object();
  const render::CameraSpec spec = camera_of(report, flags.load().camera);
  const auto [w, h] = f.size.empty() ? std::pair<int, int>{0, 0} : parse_size(f.size);
  const render::Intrinsics camera = render::intrinsics_of(spec, w, h);
  const PhotoSchedule schedule = schedule_of(plan, plan_is_dir, f);
  if (schedule.poses.empty()) throw InputError(schedule.source + ": no photos to render");
  const fs::path out = output_dir_of(f, plan, plan_is_dir);
  std::vector<fs::path> inputs = {plan_is_dir ? plan / "report.json" : plan};
  for (const std::string& file : {f.cloud, f.mesh})
    if (!file.empty()) inputs.emplace_back(file);
  io::StagedDir::check(out, inputs);  // a bad --out fails before the work

  const LoadedScene scene = load_scene(f, plan, plan_is_dir, report);
  spdlog::info("scene: {} {} from {} ({:.0f} ms); camera {}x{} px, {:.1f} x {:.1f} deg{}; {} photos {}",
               scene.scene->primitives(), f.mesh.empty() ? "discs" : "triangles", scene.file.string(), scene.ms,
               camera.width_px, camera.height_px, render::hfov_deg_of(camera), render::vfov_deg_of(camera),
               spec.has_sensor() ? " (from the sensor)" : "", schedule.poses.size(), schedule.source);
  if (fs::exists(scene.file)) inputs.push_back(scene.file);
  io::StagedDir dir(out, inputs);
  fs::create_directories(dir.path("images"));
  fs::create_directories(dir.path("colmap"));
  std::vector<std::string> names;
  std::vector<Pose> local;
  std::vector<double> render_ms, write_ms, surface_share;
  ProgressBar bar(schedule.poses.size());
  const auto t_all = Clock::now();
  for (std::size_t i = 0; i < schedule.poses.size(); ++i) {
    Pose p = schedule.poses[i];
    p.position -= scene.offset;
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.%s", i + 1, f.format.c_str());
    auto t = Clock::now();
    const render::RenderedPhoto photo = render::render_photo(*scene.scene, camera, p);
    render_ms.push_back(ms_since(t));
    t = Clock::now();
    io::write_image((dir.path("images") / name).string(), photo.image, f.jpeg_quality);
    write_ms.push_back(ms_since(t));
    surface_share.push_back(static_cast<double>(photo.surface_pixels) / (static_cast<double>(camera.width_px) * camera.height_px));
    names.emplace_back(name);
    local.push_back(p);
    bar.update(i + 1);
  }
  const double total_ms = ms_since(t_all);
  const Vec3 offset = scene.offset;
  io::write_colmap_model(dir.path("colmap").string(), io::colmap_model_of(camera, names, local, offset));
  io::write_flight_log(dir.path("flight_log.csv").string(), names, local, offset);

  std::vector<double> per_photo(render_ms.size());
  for (std::size_t i = 0; i < per_photo.size(); ++i) per_photo[i] = render_ms[i] + write_ms[i];
  json r;
  r["fcplan_version"] = FCPLAN_VERSION;
  r["plan"] = f.plan;
  r["scene"] = {{"file", scene.file.string()}, {"kind", f.mesh.empty() ? "cloud as discs" : "mesh"},
                {"colour", f.mesh.empty() ? f.colour : "texture"}, {"primitives", scene.scene->primitives()},
                {"offset_m", {offset.x(), offset.y(), offset.z()}}};
  r["camera"] = {{"width_px", camera.width_px}, {"height_px", camera.height_px}, {"fx", camera.fx}, {"fy", camera.fy},
                 {"cx", camera.cx}, {"cy", camera.cy}, {"hfov_deg", render::hfov_deg_of(camera)},
                 {"vfov_deg", render::vfov_deg_of(camera)}, {"from", spec.has_sensor() ? "sensor" : "field of view"}};
  r["photos"] = {{"count", names.size()}, {"source", schedule.source}, {"format", f.format},
                 {"median_surface_share", median(surface_share)}};
  r["timings_ms"] = {{"scene", scene.ms}, {"photos_total", total_ms}, {"render_median", median(render_ms)},
                     {"write_median", median(write_ms)}, {"photo_median", median(per_photo)}};
  r["images_per_s_median"] = 1000.0 / std::max(median(per_photo), 1e-9);
  io::write_text_file(dir.path("report.json"), r.dump(2) + "\n");
  dir.commit();
  spdlog::info("wrote {}: {} photos in {:.1f} s (median {:.1f} ms a photo: {:.1f} render + {:.1f} write, {:.1f} photos/s), "
               "images/, colmap/, flight_log.csv", out.string(), names.size(), total_ms / 1000.0, median(per_photo),
               median(render_ms), median(write_ms), r["images_per_s_median"].get<double>());
  return 0;
}

}  // namespace

void register_render(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render the photos a plan's flight takes, with a COLMAP model of their poses and a flight log");
  auto flags = std::make_shared<ConfigFlags>();
  auto f = std::make_shared<RenderFlags>();
  cmd->add_option("PLAN", f->plan, "Plan folder, or a trajectory file (trajectory.csv, FC-Planner's .txt)")->required()->check(CLI::ExistingPath);
  auto* cloud = cmd->add_option("--cloud", f->cloud, "Cloud drawn as discs (default: the plan's input cloud)")->check(CLI::ExistingFile);
  cmd->add_option("--mesh", f->mesh, "Mesh (OBJ, PLY, STL, ...) drawn with a procedural texture")->check(CLI::ExistingFile)->excludes(cloud);
  auto* photos = cmd->add_option("--photos", f->photos, "photos.csv: the poses to photograph (default: the plan's photos.csv)")->check(CLI::ExistingFile);
  cmd->add_option("--every", f->every_s, "A photo every S seconds along the trajectory (default 2 without photos.csv)")
      ->check(positive_number())->excludes(photos);
  cmd->add_option("--size", f->size, "Image size WIDTHxHEIGHT (default: the camera's, else 1280x868)");
  cmd->add_option("-o,--out", f->out, "Output folder (default: PLAN-render beside the plan)");
  cmd->add_option("--format", f->format, "Image files: jpg (default) or png");
  cmd->add_option("--jpeg-quality", f->jpeg_quality, "JPEG quality 1..100 (default 95)")->check(CLI::Range(1, 100));
  cmd->add_option("--disc-radius", f->radius_factor, "Disc radius in local point spacings (default 0.8)")->check(positive_number());
  cmd->add_option("--colour", f->colour, "Discs: texture (default: painted where each ray meets them) or point (each its own colour)");
  cmd->add_option("--texture", f->texture_m, "The texture's finest wavelength in metres (default 0.05)")->check(positive_number());
  flags->add_to(cmd);
  cmd->callback([flags, f] {
    const int rc = guarded([&] { return run_render(*f, *flags); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
