#include <gtest/gtest.h>

#include "fcplan/core/config.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/config_file.hpp"

namespace fcplan {
namespace {

TEST(Config, DefaultsAreValid) { EXPECT_NO_THROW(PlannerConfig{}.validate()); }

TEST(Config, ValidateNamesEveryBadField) {
  PlannerConfig c;
  c.camera.hfov_deg = -5;
  c.camera.max_range_m = 0;
  c.limits.v_max_mps = std::nan("");
  try {
    c.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 3u);
    EXPECT_NE(e.problems()[0].find("camera.hfov_deg"), std::string::npos);
    EXPECT_NE(e.problems()[1].find("camera.max_range_m"), std::string::npos);
    EXPECT_NE(e.problems()[2].find("limits.v_max_mps"), std::string::npos);
  }
}

TEST(ConfigFile, ReadsSectionsAndOverrides) {
  PlannerConfig c;
  io::apply_config_text(c, "seed: 7\ncamera:\n  max_range_m: 8\nscene:\n  start_m: [10, 0, 0]\n", "test.yaml");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(*c.camera.max_range_m, 8.0);
  EXPECT_DOUBLE_EQ(c.scene.start_m->x(), 10.0);
  io::apply_override(c, "planning.refine=false");
  EXPECT_FALSE(c.planning.refine);
  io::apply_override(c, "scene.start_m=1,2,3");
  EXPECT_DOUBLE_EQ(c.scene.start_m->z(), 3.0);
  io::apply_override(c, "scene.start_m=null");  // back to derived from the cloud
  EXPECT_FALSE(c.scene.start_m);
  io::apply_override(c, "viewpoints.method=paper");
  EXPECT_EQ(c.viewpoints.method, ViewpointMethod::kPaper);
}

// Knobs no plan should need live in each section's advanced map; the old key names the new one.
TEST(ConfigFile, AdvancedKnobsAndTheirOldKeys) {
  PlannerConfig c;
  io::apply_config_text(c, "viewpoints:\n  distance_m: 6\n  advanced:\n    greedy_tolerance: 0.05\n", "a.yaml");
  EXPECT_DOUBLE_EQ(c.viewpoints.advanced.greedy_tolerance, 0.05);
  EXPECT_DOUBLE_EQ(*c.viewpoints.distance_m, 6.0);
  io::apply_override(c, "planning.advanced.polish_neighbours=3");
  EXPECT_EQ(c.planning.advanced.polish_neighbours, 3);
  for (const auto& [text, origin] : {std::pair{std::string("viewpoints:\n  greedy_tolerance: 0.05\n"), "a.yaml"}}) {
    try {
      io::apply_config_text(c, text, origin);
      FAIL();
    } catch (const ConfigError& e) {
      ASSERT_EQ(e.problems().size(), 1u);
      EXPECT_NE(e.problems()[0].find("viewpoints.greedy_tolerance is now viewpoints.advanced.greedy_tolerance"),
                std::string::npos) << e.problems()[0];
    }
  }
  try {
    io::apply_override(c, "trajectory.check_dt_s=0.02");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.advanced.check_dt_s"), std::string::npos) << e.what();
  }
  // to_yaml writes the advanced map back as it reads it.
  PlannerConfig back;
  io::apply_config_text(back, io::to_yaml(c), "roundtrip");
  EXPECT_EQ(io::config_values(c), io::config_values(back));
  EXPECT_THROW(io::apply_override(c, "viewpoints.method=best"), ConfigError);
}

// Each problem once: a bad value is not reported again by a rule between fields, nor per component.
TEST(Config, EachProblemIsReportedOnce) {
  PlannerConfig c;
  c.viewpoints.coverage_target = -1;
  c.scene.start_m = Vec3::Constant(std::nan(""));
  c.viewpoints.distance_m = -2;
  c.viewpoints.min_clearance_m = 3;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 3u) << e.what();
  }
  // The cross-field rules: all in validate(), before any stage runs.
  PlannerConfig far;
  far.viewpoints.distance_m = 30;  // even 0.45 D is beyond the 11 m range
  far.viewpoints.min_clearance_m = 3;
  try {
    far.validate();
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_NE(e.problems()[0].find("is too far for camera.max_range_m"), std::string::npos);
  }
  PlannerConfig tight;
  tight.viewpoints.distance_m = 0.3;
  tight.viewpoints.min_clearance_m = 0.1;
  EXPECT_THROW(tight.validate(), ConfigError);  // the drone radius reaches the viewpoints
}

// A stage called alone needs the values plan_scene would derive: validate() names each unset one.
TEST(Config, AStageNamesTheValuesItNeedsUnset) {
  try {
    ViewpointStageConfig(PlannerConfig{}).validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoints.distance_m is unset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scene.map_resolution_m is unset"), std::string::npos) << e.what();
  }
}

TEST(ConfigFile, UnknownKeySuggestsClosest) {
  PlannerConfig c;
  try {
    io::apply_config_text(c, "camera:\n  hfov_dg: 60\n", "my.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].find("my.yaml"), std::string::npos);
    EXPECT_NE(e.problems()[0].find("camera.hfov_dg"), std::string::npos);
    EXPECT_NE(e.problems()[0].find("camera.hfov_deg"), std::string::npos);
  }
  EXPECT_THROW(io::apply_override(c, "camra.hfov_deg=3"), ConfigError);
  EXPECT_EQ(io::closest_key("max_range"), "camera.max_range_m");
}

// Problems name the file and line; a key set twice is an error (YAML's last one would win
// silently), and an unknown section gets the nearest one.
TEST(ConfigFile, LinesKeysSetTwiceAndSectionTypos) {
  PlannerConfig c;
  try {
    io::apply_config_text(c, "camera:\n  hfov_deg: 80\n  hfov_deg: 20\ncameras:\n  x: 1\nseed: 1\nseed: 2\n", "my.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 3u);
    EXPECT_EQ(e.problems()[0], "my.yaml:3: camera.hfov_deg is set twice (first on line 2); keep one");
    EXPECT_EQ(e.problems()[1], "my.yaml:4: unknown section \"cameras\"; did you mean \"camera\"?");
    EXPECT_EQ(e.problems()[2], "my.yaml:7: seed is set twice (first on line 6); keep one");
  }
  try {
    io::apply_config_text(c, "scene:\n  drone_radius_m: big\n", "my.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].rfind("my.yaml:2: scene.drone_radius_m must be", 0), 0u) << e.problems()[0];
  }
}

// Every unknown key is named; the first three get a suggestion, and a key too long to be near any
// gets none (fuzz_config: a file of garbage keys cost an edit distance per key and valid key).
TEST(ConfigFile, ManyUnknownKeysAreAllNamed) {
  PlannerConfig c;
  std::string text = "camera:\n";
  for (int i = 0; i < 6; ++i) text += "  hfov_dg" + std::to_string(i) + ": 60\n";
  text += "  " + std::string(60, 'h') + ": 1\n";
  try {
    io::apply_config_text(c, text, "my.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 7u);
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_NE(e.problems()[i].find("unknown key \"camera."), std::string::npos) << e.problems()[i];
      EXPECT_EQ(e.problems()[i].find("did you mean") != std::string::npos, i < 3) << e.problems()[i];
    }
  }
  EXPECT_EQ(io::closest_key("camera." + std::string(60, 'h')), "");
}

TEST(ConfigFile, BadValueAndBadYamlAreNamed) {
  PlannerConfig c;
  try {
    io::apply_config_text(c, "camera:\n  hfov_deg: wide\n", "x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.hfov_deg must be a number"), std::string::npos);
  }
  EXPECT_THROW(io::apply_config_text(c, "camera: [1, 2\n", "x.yaml"), InputError);
  EXPECT_THROW(io::apply_config_file(c, "/nonexistent/file.yaml"), InputError);
}

TEST(ConfigFile, YamlRoundTrip) {
  PlannerConfig c;
  c.camera.hfov_deg = 61.25;
  c.planning.mode = PlanningMode::kGlobal;
  c.scene.start_m = Vec3(1.5, -2, 3);
  PlannerConfig back;
  io::apply_config_text(back, io::to_yaml(c), "roundtrip");
  EXPECT_EQ(io::config_values(c), io::config_values(back));
}

}  // namespace
}  // namespace fcplan
