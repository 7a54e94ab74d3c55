// `fcplan skeleton CLOUD --out DIR`: the skeleton-based space decomposition alone (paper IV).
// Writes report.json (counts, timings, parameters), skeleton.ply (vertices and edges coloured by
// branch), subspaces.ply (the cloud coloured by subspace) and decomposition.json (which
// `fcplan view DIR` draws) into DIR, all at once through a staged folder.
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/io/decomposition_file.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/skeleton/decomposition.hpp"

namespace fcplan::app {
namespace {

struct SkeletonFlags {
  std::string cloud, out;
  ConfigFlags config;
};

// Each vertex takes the colour of the (last) branch it lies on; vertices on none are grey.
std::vector<io::Rgb> vertex_colours(const Skeleton& s) {
  std::vector<io::Rgb> colours(s.vertices.size(), io::Rgb{128, 128, 128});
  for (std::size_t b = 0; b < s.branches.size(); ++b)
    for (int v : s.branches[b]) colours[v] = io::palette(static_cast<int>(b));
  return colours;
}

nlohmann::json report_of(const SkeletonFlags& f, const PlannerConfig& config, const DecompositionResult& r,
                         std::size_t points, double read_ms, double cpu_ms) {
  const auto& d = r.diagnostics;
  nlohmann::json j;
  j["input"] = {{"cloud", f.cloud}, {"points", points}};
  j["counts"] = {{"points", points},
                 {"subspaces", r.decomposition.subspace_count},
                 {"skeleton_vertices", r.skeleton.vertices.size()},
                 {"skeleton_edges", r.skeleton.edges.size()},
                 {"joints", r.skeleton.joints.size()},
                 {"thinned_points", d.thinned_points},
                 {"rosa_points", d.rosa_points},
                 {"pivots", d.pivots},
                 {"pruned_branches", d.pruned_branches},
                 {"ground_points", r.ground.points.size()},
                 {"slab_allocated", d.slab_allocated},
                 {"nearest_allocated", d.nearest_allocated}};
  j["timings_ms"] = {{"read", read_ms},         {"decomposition", r.time_ms}, {"decomposition_cpu", cpu_ms},
                     {"prepare", d.prepare_ms}, {"rosa", d.rosa_ms},        {"graph", d.graph_ms},
                     {"branches", d.branches_ms}, {"allocate", d.allocate_ms}};
  j["ground"] = {{"found", r.ground.found}, {"top_z_m", r.ground.top_z_m}};
  j["thin_cell_m"] = d.thin_cell_m;
  j["fallback"] = d.fallback;
  j["parameters"] = io::config_values(config);
  return j;
}

int run(const SkeletonFlags& f) {
  const PlannerConfig config = f.config.load();
  const auto threads = f.config.limit_threads();
  io::StagedDir::check(f.out, {f.cloud});  // refuses an --out it may not replace before the work
  const auto t0 = std::chrono::steady_clock::now();
  const io::CloudReadResult read = io::read_cloud(f.cloud);
  const double read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : read.warnings) spdlog::warn("{}: {}", f.cloud, w);
  const SurfaceCloud& cloud = read.cloud;
  spdlog::info("read {} points in {:.1f} ms", cloud.points.size(), read_ms);

  const std::clock_t cpu0 = std::clock();  // process CPU time: every thread's share counts
  const DecompositionResult r = decompose(cloud, config.skeleton);
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  if (!r.diagnostics.fallback.empty()) spdlog::warn("one subspace along the principal axis: {}", r.diagnostics.fallback);
  spdlog::info("{} subspaces, {} skeleton vertices, {} joints in {:.1f} ms{}", r.decomposition.subspace_count,
               r.skeleton.vertices.size(), r.skeleton.joints.size(), r.time_ms,
               r.ground.found ? " (ground set aside: " + std::to_string(r.ground.points.size()) + " points)" : "");

  // The PLY files are in the input frame (local + offset), to overlay on the input cloud;
  // decomposition.json stays in the local frame, as its reader expects.
  const auto input_frame = [&](std::vector<Vec3> points) {
    for (Vec3& p : points) p += cloud.offset_m;
    return points;
  };
  io::StagedDir dir(f.out, {f.cloud});
  io::write_text_file(dir.path("report.json"), report_of(f, config, r, cloud.points.size(), read_ms, cpu_ms).dump(2) + "\n");
  io::write_ply_lines(dir.path("skeleton.ply").string(), input_frame(r.skeleton.vertices), r.skeleton.edges,
                      vertex_colours(r.skeleton));
  std::vector<io::Rgb> colours;
  colours.reserve(cloud.points.size());
  for (int s : r.decomposition.subspace_of_point) colours.push_back(io::palette(s));
  io::write_ply_points(dir.path("subspaces.ply").string(), input_frame(cloud.points), colours);
  io::write_decomposition_json(dir.path("decomposition.json"), r.skeleton, r.decomposition);
  dir.commit();
  spdlog::info("wrote {}", f.out);
  return 0;
}

}  // namespace

void register_skeleton(CLI::App& app) {
  auto* cmd = app.add_subcommand("skeleton", "Decompose a cloud into subspaces along its skeleton (paper IV)");
  auto f = std::make_shared<SkeletonFlags>();
  cmd->add_option("cloud", f->cloud, "Surface cloud: PCD, PLY, text x y z, or a mesh")->required();
  cmd->add_option("--out", f->out, "Output folder (report.json, skeleton.ply, subspaces.ply, decomposition.json)")
      ->required();
  f->config.add_to(cmd);
  cmd->callback([f] {
    const int rc = guarded([&] { return run(*f); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
