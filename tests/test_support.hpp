// Helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fcplan/core/config.hpp"
#include "fcplan/scenes/synthetic.hpp"

namespace fcplan::test {

// The defaults with every scene-derived value set to the paper's (BENCHMARK.md: a 0.4 m map,
// D = 8 m, 3 m viewpoint clearance, a 2 m junction radius, the metric's 0.2 m grid, a start at
// the origin, no ground): what a test of one stage gives it, as plan_scene would have derived.
inline PlannerConfig paper_config() {
  PlannerConfig c;
  c.scene.start_m = Vec3::Zero();
  c.scene.has_ground = false;
  c.scene.ground_z_m = 0.0;
  c.scene.map_resolution_m = 0.4;
  c.viewpoints.distance_m = 8.0;
  c.viewpoints.min_clearance_m = 3.0;
  c.planning.junction_radius_m = 2.0;
  c.eval.voxel_m = 0.2;
  return c;
}

// What `fcplan demo` plans a synthetic scene with: its start and ground; plan_scene derives the rest.
inline PlannerConfig demo_config(const scenes::SyntheticScene& scene) {
  PlannerConfig c;
  c.scene.start_m = scene.start_m;
  c.scene.has_ground = scene.has_ground;
  c.scene.ground_z_m = scene.ground_z_m;
  return c;
}

// The shared/ folder (scenes, references, tsplib): ../shared beside the checkout, or $FCPLAN_SHARED.
inline std::filesystem::path shared_dir() {
  const char* env = std::getenv("FCPLAN_SHARED");
  return std::filesystem::path(env ? env : FCPLAN_SHARED_DIR);
}

// Whether a shared file is there; the caller returns when not. A user's bare clone has no
// ../shared: the test is skipped, and one line naming the file goes to $FCPLAN_SKIP_LOG (the test
// script prints those). Under CI (CI=true), which always has the data, the test FAILS instead.
inline bool require_shared(const std::string& relative) {
  const auto p = shared_dir() / relative;
  if (std::filesystem::exists(p)) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true") {
    ADD_FAILURE() << "MISSING shared data: " << p << " (CI=true: CI always has the benchmark data in ../shared)";
    return false;
  }
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string line = std::string(info ? info->test_suite_name() : "?") + "." + (info ? info->name() : "?") +
                           ": skipped, " + p.string() + " is missing";
  if (const char* log = std::getenv("FCPLAN_SKIP_LOG")) {
    if (FILE* f = std::fopen(log, "a")) {
      std::fprintf(f, "%s\n", line.c_str());
      std::fclose(f);
    }
  }
  ::testing::internal::AssertHelper(::testing::TestPartResult::kSkip, __FILE__, __LINE__, line.c_str()) =
      ::testing::Message();
  return false;
}

// A fresh empty temporary folder for one test.
inline std::filesystem::path temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("fcplan-test-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// The built command line.
inline std::string cli() { return FCPLAN_CLI; }
inline std::filesystem::path source_dir() { return FCPLAN_SOURCE_DIR; }

// A run of the command line (with -q): what it printed (stdout and stderr) and its exit code.
struct CliRun {
  std::string output;
  int exit_code = -1;
};
inline CliRun run_cli(const std::string& args) {
  CliRun r;
  FILE* p = popen((cli() + " -q " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace fcplan::test
