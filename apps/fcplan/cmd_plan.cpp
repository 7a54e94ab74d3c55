// `fcplan plan CLOUD`: the whole pipeline on a cloud or mesh file, into a plan folder.
#include <chrono>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/airspace_geojson.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "plan_run.hpp"

namespace fcplan::app {

namespace {
struct PlanFlags {
  ConfigFlags config;
  std::string cloud, eval_cloud, out;
  std::string airspace, origin, utm;  // --airspace FILE.geojson, placed with --origin or --utm
  double heading_deg = 90.0;
  double scale = 1.0, mesh_spacing_m = 0.2;
  bool no_eval = false, no_view = false, no_trajectory = false;
};

int run_plan(const PlanFlags& f) {
  auto threads = f.config.limit_threads();
  PlanRequest rq;
  rq.config = f.config.load();
  if (!f.airspace.empty()) {
    const io::Georeference georef = io::airspace_georeference(f.origin, f.utm, f.heading_deg);
    io::merge_airspace(rq.config.airspace, io::read_airspace_geojson(f.airspace, georef), f.airspace);
  } else if (!f.origin.empty() || !f.utm.empty()) {
    throw InputError("--origin and --utm place an --airspace file; give --airspace FILE.geojson (export takes its own)");
  }

  io::ReadOptions ro;
  ro.scale = f.scale;
  ro.mesh_spacing_m = f.mesh_spacing_m;
  const auto t0 = std::chrono::steady_clock::now();
  io::CloudReadResult input = io::read_cloud(f.cloud, ro);
  rq.source.read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  rq.source.path = f.cloud;
  rq.source.format = input.format;
  rq.source.encoding = input.encoding;
  rq.source.dropped = input.dropped;
  rq.source.warnings = input.warnings;
  rq.cloud = std::move(input.cloud);
  if (!f.eval_cloud.empty()) {
    rq.eval_cloud = io::read_cloud(f.eval_cloud, ro).cloud;
    rq.source.eval_path = f.eval_cloud;
  }
  rq.evaluate = !f.no_eval;
  rq.view = !f.no_view;
  rq.trajectory = !f.no_trajectory;
  rq.out_dir = f.out.empty() ? std::filesystem::path(std::filesystem::path(f.cloud).stem().string() + "-plan")
                             : std::filesystem::path(f.out);
  return run_and_write(rq);
}
}  // namespace

void register_plan(CLI::App& app) {
  auto* cmd = app.add_subcommand("plan", "Plan a coverage flight for a cloud or mesh file");
  auto f = std::make_shared<PlanFlags>();
  f->config.add_to(cmd);
  cmd->add_option("cloud", f->cloud, "Surface cloud or mesh (PCD, PLY, XYZ/TXT/CSV, OBJ, STL, DAE, ...)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--eval-cloud", f->eval_cloud, "Cloud to evaluate coverage on (default: the input)")->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", f->out, "Output folder (default: <cloud name>-plan in the working directory)");
  cmd->add_option("--scale", f->scale, "Multiply coordinates (0.001 for a file in millimetres)")->check(positive_number());
  cmd->add_option("--mesh-spacing", f->mesh_spacing_m, "Surface sampling spacing for meshes, metres")->check(positive_number());
  cmd->add_option("--airspace", f->airspace, "GeoJSON keep-outs and fence (kind, floor_m, ceiling_m), added to the config's airspace")
      ->check(CLI::ExistingFile);
  cmd->add_option("--origin", f->origin, "With --airspace: geodetic position of the plan frame's origin, LAT,LON,ALT");
  cmd->add_option("--heading", f->heading_deg, "With --origin: heading of +x, degrees clockwise from north (90: east)");
  cmd->add_option("--utm", f->utm, "With --airspace: the plan's coordinates are UTM in this zone (e.g. 32N)");
  cmd->add_flag("--no-eval", f->no_eval, "Skip the coverage evaluation");
  cmd->add_flag("--no-view", f->no_view, "Do not write view.html");
  cmd->add_flag("--no-trajectory", f->no_trajectory, "Stop at the coverage path");
  cmd->callback([f] {
    const int rc = guarded([&] { return run_plan(*f); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
