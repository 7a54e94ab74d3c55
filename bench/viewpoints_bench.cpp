// The viewpoint stage (map, candidates, greedy cover) on the benchmark scenes, in process and
// repeated, so that a change to it can be timed against the machine's noise (a whole `fcplan plan`
// run varies by ~10 % here). Reading and decomposition are done once, outside the timing.
// Run: build/bench/fcplan_micro --benchmark_filter=Viewpoints --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/skeleton/decomposition.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace {

using namespace fcplan;

void BM_Viewpoints(benchmark::State& state) {
  static const char* const kScenes[][2] = {{"pipe", "pipe.pcd"}, {"christ", "christ_full.pcd"}, {"mbs", "mbs_full.pcd"}};
  const auto& [name, file] = kScenes[state.range(0)];
  const std::filesystem::path cloud_path = std::filesystem::path(FCPLAN_SHARED_DIR) / "scenes" / file;
  if (!std::filesystem::exists(cloud_path)) {
    state.SkipWithError((cloud_path.string() + " is missing").c_str());
    return;
  }
  state.SetLabel(name);
  PlannerConfig config;
  io::apply_config_file(config, std::string(FCPLAN_SOURCE_DIR) + "/configs/" + name + ".yaml");
  const SurfaceCloud cloud = io::read_cloud(cloud_path.string()).cloud;
  const DecompositionResult decomposition = decompose(cloud, config.skeleton);
  std::size_t count = 0;
  for (auto _ : state) {
    const ViewpointResult r = generate_viewpoints(cloud, decomposition, config);
    count = r.viewpoints.size();
    benchmark::DoNotOptimize(count);
  }
  state.counters["viewpoints"] = static_cast<double>(count);
}
BENCHMARK(BM_Viewpoints)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
