// The camera from its datasheet or its name, and the GSD goal: known answers (the pinhole's
// GSD = depth x pixel pitch / focal length), the table's rows, what wins, and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "fcplan/core/camera_models.hpp"
#include "fcplan/core/camera_setup.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/config_file.hpp"

namespace fcplan {
namespace {

std::string all_problems(const ConfigError& e) {
  std::string out;
  for (const auto& p : e.problems()) out += p + "\n";
  return out;
}

TEST(CameraModels, TheIssuesSixCamerasAreInTheTableWithSaneDatasheets) {
  std::set<std::string> names;
  for (const CameraModel& m : camera_models()) {
    names.insert(std::string(m.name));
    EXPECT_GT(m.sensor_width_mm, m.sensor_height_mm) << m.name;
    // The sensor's aspect and the image's agree (square pixels within 3 %).
    const double aspect_mm = m.sensor_width_mm / m.sensor_height_mm;
    const double aspect_px = static_cast<double>(m.image_width_px) / m.image_height_px;
    EXPECT_NEAR(aspect_mm / aspect_px, 1.0, 0.03) << m.name;
    EXPECT_LT(m.pitch_min_deg, m.pitch_max_deg) << m.name;
    EXPECT_GE(m.pitch_min_deg, -90.0) << m.name;
    EXPECT_LE(m.pitch_max_deg, 90.0) << m.name;
    EXPECT_EQ(find_camera_model(m.name), &m);
  }
  for (const char* want : {"mavic3e_wide", "m30_wide", "m4e_wide", "p1_35mm", "h20_wide", "x10_wide"})
    EXPECT_TRUE(names.count(want)) << want;
  EXPECT_GE(names.size(), 6u);
  EXPECT_EQ(find_camera_model("nope"), nullptr);
  EXPECT_EQ(closest_camera_model("mavic3_wide"), "mavic3e_wide");
}

TEST(CameraModels, AWideCameraOf24MmEquivalentHasAbout84DegreesDiagonal) {
  // The makers publish the wide cameras of the Mavic 3E and the Matrice 30 as 84 deg diagonal field
  // of view (24 mm equivalent): the table's sensor and focal length must give that back.
  for (const char* name : {"mavic3e_wide", "m30_wide"}) {
    const CameraModel& m = *find_camera_model(name);
    const double diag = std::hypot(m.sensor_width_mm, m.sensor_height_mm);
    const double dfov = 2.0 * std::atan(diag / (2.0 * m.focal_length_mm)) * 180.0 / M_PI;
    EXPECT_NEAR(dfov, 84.0, 1.0) << name;
  }
}

TEST(CameraSetup, APlaneFacingTheCameraAtDHasGsdDTimesPixelPitchOverFocalLength) {
  CameraConfig c;
  c.sensor_width_mm = 13.2, c.sensor_height_mm = 8.8, c.focal_length_mm = 8.8;
  c.image_width_px = 5472, c.image_height_px = 3648;
  const double pitch_mm = 13.2 / 5472;
  for (const double d : {1.0, 4.0, 12.5}) {
    const double expected = d * 1000.0 * pitch_mm / 8.8;
    EXPECT_NEAR(*c.gsd_mm_per_px(d), expected, 0.01 * expected) << d;
  }
  // The field of view follows from the datasheet.
  EXPECT_NEAR(c.hfov(), 2.0 * std::atan(13.2 / 17.6) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(c.vfov(), 2.0 * std::atan(8.8 / 17.6) * 180.0 / M_PI, 1e-9);
  // The derived distance inverts it; the range is where a pixel covers 1.25 times the goal.
  PlannerConfig config;
  config.camera = c;
  config.capture.gsd_mm_per_px = 2.0;
  const CameraSetup setup = resolve_capture(config);
  ASSERT_TRUE(config.viewpoints.distance_m.has_value());
  EXPECT_NEAR(*config.camera.gsd_mm_per_px(*config.viewpoints.distance_m), 2.0, 1e-9);
  EXPECT_NEAR(*config.camera.gsd_mm_per_px(config.camera.range()), 2.5, 1e-9);
  const auto said = [&](const std::string& key) {
    return std::any_of(setup.derived.begin(), setup.derived.end(), [&](const DerivedValue& d) { return d.key == key; });
  };
  EXPECT_TRUE(said("viewpoints.distance_m"));
  EXPECT_TRUE(said("camera.max_range_m"));
  EXPECT_TRUE(said("camera.hfov_deg"));
}

TEST(CameraSetup, AModelFillsTheDatasheetAndTheGimbalAndExplicitValuesWinAndAreSaid) {
  PlannerConfig config;
  config.camera.model = "mavic3e_wide";
  config.camera.pitch_max_deg = 20.0;
  const CameraSetup setup = resolve_capture(config);
  const CameraModel& row = *find_camera_model("mavic3e_wide");
  EXPECT_EQ(*config.camera.focal_length_mm, row.focal_length_mm);
  EXPECT_EQ(*config.camera.image_width_px, row.image_width_px);
  EXPECT_EQ(config.camera.pitch_min(), row.pitch_min_deg);
  EXPECT_EQ(config.camera.pitch_max(), 20.0);
  ASSERT_EQ(setup.overrides.size(), 1u);
  EXPECT_NE(setup.overrides[0].find("camera.pitch_max_deg = 20 is set explicitly and wins"), std::string::npos)
      << setup.overrides[0];
  EXPECT_TRUE(config.camera.gsd_mm_per_px(1.0).has_value());
}

TEST(CameraSetup, ACameraGivenByAnglesAloneStaysValidAndHasNoGsd) {
  PlannerConfig config;
  config.camera.hfov_deg = 60.0;
  config.camera.vfov_deg = 45.0;
  const CameraSetup setup = resolve_capture(config);
  EXPECT_EQ(config.camera.hfov(), 60.0);
  EXPECT_FALSE(config.camera.gsd_mm_per_px(5.0).has_value());
  EXPECT_TRUE(setup.derived.empty());
  // The benchmark camera when nothing is set.
  const CameraConfig none;
  EXPECT_EQ(none.hfov(), 75.0);
  EXPECT_EQ(none.vfov(), 55.0);
  EXPECT_EQ(none.range(), 11.0);
}

TEST(CameraSetup, AGsdWithADistanceOrRangeNamesBothKeys) {
  for (const std::string key : {"viewpoints.distance_m", "camera.max_range_m"}) {
    PlannerConfig config;
    config.camera.model = "p1_35mm";
    config.capture.gsd_mm_per_px = 3.0;
    io::apply_override(config, key + "=7");
    try {
      resolve_capture(config);
      ADD_FAILURE() << key << ": no error";
    } catch (const ConfigError& e) {
      const std::string text = all_problems(e);
      EXPECT_NE(text.find("capture.gsd_mm_per_px"), std::string::npos) << text;
      EXPECT_NE(text.find(key), std::string::npos) << text;
    }
  }
  // Without a datasheet, a GSD cannot be met: said so.
  PlannerConfig angles_only;
  angles_only.capture.gsd_mm_per_px = 3.0;
  try {
    resolve_capture(angles_only);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(all_problems(e).find("needs the camera's datasheet"), std::string::npos) << all_problems(e);
  }
}

TEST(CameraSetup, BadCamerasAreRefusedByName) {
  PlannerConfig unknown;
  unknown.camera.model = "mavic3_wide";
  try {
    unknown.validate();
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(all_problems(e).find("did you mean \"mavic3e_wide\""), std::string::npos) << all_problems(e);
  }
  PlannerConfig half;
  half.camera.focal_length_mm = 8.8;
  try {
    half.validate();
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(all_problems(e).find("camera.sensor_width_mm"), std::string::npos) << all_problems(e);
  }
}

TEST(CameraSetup, AResolvedConfigWrittenAsYamlPlansTheSame) {
  PlannerConfig config;
  io::apply_config_text(config, "camera:\n  model: m30_wide\ncapture:\n  gsd_mm_per_px: 1.5\n", "cam.yaml");
  resolve_capture(config);
  PlannerConfig back;
  io::apply_config_text(back, io::to_yaml(config), "roundtrip");
  EXPECT_EQ(io::config_values(config), io::config_values(back));
  PlannerConfig again = back;
  EXPECT_NO_THROW(resolve_capture(again));  // the derived distance and range agree with the GSD
  EXPECT_EQ(io::config_values(again), io::config_values(back));
}

}  // namespace
}  // namespace fcplan
