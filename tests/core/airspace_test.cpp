// The airspace (issue 21): signed margins with known answers, every malformed limit named, the
// config section read from YAML and written back.
#include <gtest/gtest.h>

#include <cmath>

#include "fcplan/core/airspace.hpp"
#include "fcplan/core/config.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/config_file.hpp"

namespace fcplan {
namespace {

Ring square(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}; }

bool same(const Airspace& a, const Airspace& b) {
  return a.keep_out_boxes_m == b.keep_out_boxes_m && a.keep_out_prisms == b.keep_out_prisms && a.fence_m == b.fence_m &&
         a.ceiling_m == b.ceiling_m;
}

std::vector<std::string> problems_of(const Airspace& a) {
  std::vector<std::string> out;
  a.validate(out);
  return out;
}

bool any_has(const std::vector<std::string>& v, const std::string& part) {
  for (const auto& s : v)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

TEST(Airspace, MarginsHaveKnownAnswers) {
  Airspace a;
  EXPECT_TRUE(std::isinf(airspace_margin_m(a, Vec3(1, 2, 3), 0.0)));
  a.keep_out_boxes_m = {{0, 0, 0, 2, 2, 2}};
  std::string limit;
  EXPECT_NEAR(airspace_margin_m(a, Vec3(5, 1, 1), 0.0, &limit), 3.0, 1e-12);
  EXPECT_EQ(limit, "airspace.keep_out_boxes_m[0]");
  EXPECT_NEAR(airspace_margin_m(a, Vec3(1, 1, 1.5), 0.0), -0.5, 1e-12);  // inside: by how deep
  EXPECT_NEAR(airspace_margin_m(a, Vec3(3, 3, 1), 0.0), std::sqrt(2.0), 1e-12);  // off an edge
  // A prism over an L-shaped polygon (not convex), from z = 1 to 4.
  a.keep_out_boxes_m.clear();
  a.keep_out_prisms = {{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}, {0, 0}}, 1.0, 4.0}};
  EXPECT_NEAR(airspace_margin_m(a, Vec3(3, 3, 2), 0.0), 2.0, 1e-12);   // in the L's notch: 2 m from both inner edges
  EXPECT_NEAR(airspace_margin_m(a, Vec3(0.5, 2, 2), 0.0), -0.5, 1e-12);
  EXPECT_NEAR(airspace_margin_m(a, Vec3(0.5, 2, 6), 0.0), 2.0, 1e-12);  // above it
  EXPECT_NEAR(airspace_margin_m(a, Vec3(0.5, 2, 3.8), 0.0), -0.2, 1e-12);
  EXPECT_NEAR(airspace_margin_m(a, Vec3(-3, 2, 8), 0.0), 5.0, 1e-12);  // off its top edge: hypot(3, 4)
  // A fence: positive inside, negative outside; a ceiling counted from home.
  a.keep_out_prisms.clear();
  a.fence_m = square(-10, -10, 10, 10);
  a.ceiling_m = 30.0;
  EXPECT_NEAR(airspace_margin_m(a, Vec3(7, 0, 5), 2.0, &limit), 3.0, 1e-12);
  EXPECT_EQ(limit, "airspace.fence_m");
  EXPECT_NEAR(airspace_margin_m(a, Vec3(12, 0, 5), 2.0), -2.0, 1e-12);
  EXPECT_NEAR(airspace_margin_m(a, Vec3(0, 0, 31), 2.0, &limit), 1.0, 1e-12);  // home 2 m: the ceiling is at 32
  EXPECT_EQ(limit, "airspace.ceiling_m");
  EXPECT_NEAR(airspace_margin_m(a, Vec3(0, 0, 33), 2.0), -1.0, 1e-12);
}

// A brute-force oracle for the box and prism distances: the nearest of a dense set of points on
// the volumes' surfaces.
TEST(Airspace, OutsideMarginIsTheDistanceToTheVolume) {
  Airspace a;
  a.keep_out_prisms = {{{{0, 0}, {3, 0}, {1, 2}, {0, 0}}, 0.0, 2.0}};  // a triangle, 2 m tall
  std::vector<Vec3> surface;
  const Ring& r = a.keep_out_prisms[0].polygon;
  for (double z = 0.0; z <= 2.0 + 1e-9; z += 0.02)
    for (std::size_t e = 0; e + 1 < r.size(); ++e)
      for (double t = 0.0; t < 1.0; t += 0.005)
        surface.emplace_back(r[e][0] + t * (r[e + 1][0] - r[e][0]), r[e][1] + t * (r[e + 1][1] - r[e][1]), z);
  for (double x = 0.0; x <= 3.0; x += 0.02)
    for (double y = 0.0; y <= 2.0; y += 0.02)
      if (ring_contains(r, x, y))
        for (double z : {0.0, 2.0}) surface.emplace_back(x, y, z);
  for (const Vec3& p : {Vec3(4, 1, 1), Vec3(-1, -1, 3), Vec3(1.2, 0.8, 3.5), Vec3(2.5, 2.5, -1)}) {
    double best = 1e9;
    for (const Vec3& s : surface) best = std::min(best, (s - p).norm());
    EXPECT_NEAR(airspace_margin_m(a, p, 0.0), best, 0.03) << p.transpose();
  }
}

TEST(Airspace, ValidationNamesEachBadLimit) {
  Airspace a;
  a.keep_out_boxes_m = {{0, 0, 0, 1, 1, 1}, {0, 5, 0, 1, 4, 1}};
  a.keep_out_prisms = {{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.0, 1.0},               // open
                       {{{0, 0}, {3, 3}, {3, 0}, {0, 1}, {0, 0}}, 0.0, 1.0},       // a bow tie
                       {square(0, 0, 1, 1), 3.0, 1.0}};                           // floor above ceiling
  a.fence_m = {{0, 0}, {1, 0}, {0, 0}};
  a.ceiling_m = -5.0;
  const auto p = problems_of(a);
  EXPECT_EQ(p.size(), 6u);
  EXPECT_TRUE(any_has(p, "airspace.keep_out_boxes_m[1]: ymin = 5 is not below ymax = 4")) << ::testing::PrintToString(p);
  EXPECT_TRUE(any_has(p, "airspace.keep_out_prisms[0].polygon is an open ring"));
  EXPECT_TRUE(any_has(p, "airspace.keep_out_prisms[1].polygon crosses itself: edge 0 meets edge 2")) << ::testing::PrintToString(p);
  EXPECT_TRUE(any_has(p, "airspace.keep_out_prisms[2]: floor_m = 3 is not below ceiling_m = 1"));
  EXPECT_TRUE(any_has(p, "airspace.fence_m has 3 vertices"));
  EXPECT_TRUE(any_has(p, "airspace.ceiling_m must be a height > 0 above home, got -5"));
  EXPECT_TRUE(problems_of(Airspace{}).empty());
  Airspace line;
  line.fence_m = {{0, 0}, {1, 1}, {2, 2}, {0, 0}};
  EXPECT_TRUE(any_has(problems_of(line), "encloses no area"));
}

TEST(Airspace, AStageWithAnAirspaceNeedsTheStart) {
  PlannerConfig c;
  c.airspace.ceiling_m = 40.0;
  c.scene.start_m.reset();
  try {
    ViewpointStageConfig(c).validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(any_has(e.problems(), "scene.start_m")) << ::testing::PrintToString(e.problems());
  }
}

TEST(Airspace, TranslateMovesEveryLimit) {
  Airspace a;
  a.keep_out_boxes_m = {{0, 0, 0, 1, 1, 1}};
  a.keep_out_prisms = {{square(0, 0, 1, 1), 0.0, 1.0}};
  a.fence_m = square(-5, -5, 5, 5);
  a.ceiling_m = 20.0;
  Airspace b = a;
  b.translate(Vec3(10, 20, 30));
  EXPECT_EQ(b.keep_out_boxes_m[0], (std::array<double, 6>{10, 20, 30, 11, 21, 31}));
  EXPECT_DOUBLE_EQ(b.keep_out_prisms[0].floor_m, 30.0);
  EXPECT_DOUBLE_EQ(b.fence_m[0][0], 5.0);
  EXPECT_EQ(*b.ceiling_m, 20.0);  // above home, which moves with the frame too
  const Vec3 p(0.3, 4, 0.5);
  EXPECT_DOUBLE_EQ(airspace_margin_m(a, p, 0.0), airspace_margin_m(b, p + Vec3(10, 20, 30), 30.0));
  b.translate(Vec3(-10, -20, -30));
  EXPECT_TRUE(same(b, a));
}

TEST(AirspaceConfig, ReadsTheSectionAndWritesItBack) {
  PlannerConfig c;
  io::apply_config_text(c,
                        "airspace:\n"
                        "  keep_out_boxes_m: [[9, -25, -5, 20, -5, 45]]\n"
                        "  keep_out_prisms:\n"
                        "    - polygon: [[0, 0], [4, 0], [4, 3], [0, 0]]\n"
                        "      floor_m: 2\n"
                        "      ceiling_m: 12.5\n"
                        "  fence_m: [[-50, -50], [50, -50], [50, 50], [-50, 50], [-50, -50]]\n"
                        "  ceiling_m: 40\n",
                        "site.yaml");
  ASSERT_EQ(c.airspace.keep_out_boxes_m.size(), 1u);
  EXPECT_EQ(c.airspace.keep_out_boxes_m[0], (std::array<double, 6>{9, -25, -5, 20, -5, 45}));
  ASSERT_EQ(c.airspace.keep_out_prisms.size(), 1u);
  EXPECT_EQ(c.airspace.keep_out_prisms[0].polygon.size(), 4u);
  EXPECT_DOUBLE_EQ(c.airspace.keep_out_prisms[0].ceiling_m, 12.5);
  EXPECT_EQ(c.airspace.fence_m.size(), 5u);
  EXPECT_EQ(*c.airspace.ceiling_m, 40.0);
  EXPECT_NO_THROW(c.validate());
  PlannerConfig back;
  io::apply_config_text(back, io::to_yaml(c), "written.yaml");
  EXPECT_TRUE(same(back.airspace, c.airspace));
  io::apply_override(back, "airspace.ceiling_m=60");
  EXPECT_EQ(*back.airspace.ceiling_m, 60.0);
  io::apply_override(back, "airspace.keep_out_boxes_m=[]");
  EXPECT_TRUE(back.airspace.keep_out_boxes_m.empty());
  // The presets have no airspace: nothing is written for it but its empty defaults.
  EXPECT_TRUE(PlannerConfig{}.airspace.empty());
}

TEST(AirspaceConfig, AMalformedEntryIsNamed) {
  for (const auto& [text, part] :
       {std::pair<std::string, std::string>{"airspace:\n  keep_out_boxes_m: [[1, 2, 3]]\n", "airspace.keep_out_boxes_m"},
        {"airspace:\n  keep_out_prisms:\n    - polygon: [[0, 0], [1, 0], [0, 1], [0, 0]]\n      floor_m: 1\n",
         "airspace.keep_out_prisms"},
        {"airspace:\n  fence_m: 12\n", "airspace.fence_m"},
        {"airspace:\n  celing_m: 40\n", "airspace.ceiling_m"}}) {
    PlannerConfig c;
    try {
      io::apply_config_text(c, text, "site.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_TRUE(any_has(e.problems(), part)) << text << ::testing::PrintToString(e.problems());
    }
  }
}

}  // namespace
}  // namespace fcplan
