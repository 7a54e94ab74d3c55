// `fcplan tsp FILE`: solves a TSPLIB problem (TSP or ATSP) as a closed tour with the library's tour
// solver and prints its length by TSPLIB's rules and the time taken. How the solver is benchmarked
// (scripts/bench_tsp.sh), and a useful tool of its own.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "app.hpp"
#include "commands.hpp"
#include "fcplan/io/tsplib.hpp"
#include "fcplan/planning/tsp/tsp.hpp"

namespace fcplan::app {
namespace {

struct TspFlags {
  std::string file, tour_out;
  double time_limit_s = 0.0;
  long long seed = 1;
  int iterations = -1;
  bool json = false;
};

int run_tsp(const TspFlags& f) {
  const io::TsplibInstance inst = io::read_tsplib(f.file);
  tsp::SolverOptions options;
  options.seed = static_cast<std::uint64_t>(f.seed);
  options.iterations = f.iterations;
  options.time_limit_s = f.time_limit_s;
  const auto t0 = std::chrono::steady_clock::now();
  const tsp::CostMatrix cost = inst.cost_matrix();
  const tsp::TourResult result = tsp::solve_tour(cost, 0, options);
  const double time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double length = inst.tour_length(result.order);
  if (!f.tour_out.empty())
    io::write_tsplib_tour(f.tour_out, inst.name + ".tour", result.order,
                          "fcplan tsp, length " + std::to_string(static_cast<long long>(length)));
  if (f.json) {
    nlohmann::json j{{"name", inst.name},     {"dimension", inst.dimension}, {"length", length},
                     {"time_ms", time_ms},    {"iterations", result.iterations}, {"exact", result.exact},
                     {"seed", f.seed}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << inst.name << ": length " << length << ", " << time_ms << " ms (" << result.iterations
              << " kicks" << (result.exact ? ", exact" : "") << ")\n";
  }
  return 0;
}

}  // namespace

void register_tsp(CLI::App& app) {
  auto* cmd = app.add_subcommand("tsp", "Solve a TSPLIB problem (TSP or ATSP) as a closed tour");
  auto f = std::make_shared<TspFlags>();
  cmd->add_option("file", f->file, "TSPLIB file (.tsp or .atsp)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--time-limit", f->time_limit_s, "Stop the kicks after this many seconds (0 = no limit)")
      ->check(non_negative_real());
  cmd->add_option("--seed", f->seed, "Random seed of the kicks")->check(non_negative_number());
  cmd->add_option("--iterations", f->iterations, "Kicks of the iterated search (default: 4 x nodes, at least 200)")
      ->check(non_negative_number());
  cmd->add_flag("--json", f->json, "Print one JSON object (keys length, time_ms, ...)");
  cmd->add_option("--tour", f->tour_out, "Write the tour to this file (TSPLIB TOUR format)");
  cmd->callback([f] {
    const int rc = guarded([&] { return run_tsp(*f); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fcplan::app
