// The viewer's airspace (issue 21): the limits' outlines with known edge counts, and the points
// seen only from forbidden space carried from report.json into the page.
#include <gtest/gtest.h>

#include "fcplan/core/error.hpp"
#include "fcplan/io/view_html.hpp"

namespace fcplan {
namespace {

TEST(ViewAirspace, OutlinesAndForbiddenOnlyPoints) {
  io::ViewData d;
  for (int i = 0; i < 10; ++i) d.points.emplace_back(i, 0, i);
  Airspace a;
  a.keep_out_boxes_m = {{20, -2, 0, 22, 2, 8}};
  a.keep_out_prisms = {{{{0, 5}, {2, 5}, {1, 7}, {0, 5}}, 1.0, 3.0}};
  a.fence_m = {{-30, -30}, {30, -30}, {30, 30}, {-30, 30}, {-30, -30}};
  a.ceiling_m = 6.0;
  const nlohmann::json report = {{"airspace", {{"seen_only_from_forbidden_point_indices", {7, 8, 9, 42}}}}};
  d.set_airspace(a, 1.0, report);
  // A box 12 edges, the triangle prism 9, the fence 12, the ceiling's rectangle 4.
  EXPECT_EQ(d.airspace_edges.size(), 12u + 9u + 12u + 4u);
  for (const auto& [p, q] : d.airspace_edges) EXPECT_LE(std::max(p.z(), q.z()), 8.0 + 1e-12);
  EXPECT_EQ(d.airspace_edges.back().first.z(), 7.0);  // the ceiling above home at z = 1
  EXPECT_EQ(d.airspace_only_points, (std::vector<std::uint32_t>{7, 8, 9}));  // 42 is not a point of the cloud
  d.airspace_only_points.push_back(10);
  try {
    io::view_html(d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("airspace_only_points"), std::string::npos) << e.what();
  }
  d.set_airspace(Airspace{}, 0.0, report);
  EXPECT_TRUE(d.airspace_edges.empty());
  EXPECT_TRUE(d.airspace_only_points.empty());
}

}  // namespace
}  // namespace fcplan
