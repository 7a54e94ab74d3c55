// --airspace FILE.geojson (issue 21): a fence and keep-outs placed with an origin read back within
// 1 cm of the local polygons; every malformed feature is named with what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "fcplan/core/error.hpp"
#include "fcplan/io/airspace_geojson.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

using nlohmann::json;
const io::GeoPoint kOrigin{47.3977, 8.5456, 488.0};

// A local ring as GeoJSON [lon, lat] positions through `georef`.
json geo_ring(const Ring& ring, const io::Georeference& georef) {
  json out = json::array();
  for (const auto& v : ring) {
    const io::GeoPoint g = georef.to_geodetic(Vec3(v[0], v[1], 0.0));
    out.push_back({g.lon_deg, g.lat_deg});
  }
  return out;
}

json feature(const json& geometry, const json& props) {
  return {{"type", "Feature"}, {"geometry", geometry}, {"properties", props}};
}

std::string error_of(const json& doc) {
  const auto georef = io::Georeference::local_tangent(kOrigin, 90.0);
  try {
    io::airspace_from_geojson(doc, "site.geojson", georef);
  } catch (const InputError& e) {
    return e.what();
  }
  return "NO ERROR";
}

TEST(AirspaceGeojson, AFencePlacedWithAnOriginReadsBackWithinOneCentimetre) {
  for (const double heading : {90.0, 30.0}) {
    const auto georef = io::Georeference::local_tangent(kOrigin, heading);
    const Ring fence{{-400, -300}, {450, -320}, {430, 380}, {-410, 350}, {-400, -300}};
    const Ring crane{{20, -5}, {31, -5}, {31, 5}, {20, 5}, {20, -5}};
    const json doc = {{"type", "FeatureCollection"},
                      {"features",
                       {feature({{"type", "Polygon"}, {"coordinates", {geo_ring(fence, georef)}}}, {{"kind", "fence"}, {"ceiling_m", 120}}),
                        feature({{"type", "MultiPolygon"}, {"coordinates", {{geo_ring(crane, georef)}}}},
                                {{"kind", "keep_out"}, {"name", "crane"}, {"floor_m", -2}, {"ceiling_m", 45}})}}};
    const auto path = test::temp_dir("airspace-geojson") / "site.geojson";
    std::ofstream(path) << doc.dump(1);
    const Airspace a = io::read_airspace_geojson(path, georef);
    ASSERT_EQ(a.fence_m.size(), fence.size());
    for (std::size_t i = 0; i < fence.size(); ++i)
      EXPECT_LT(std::hypot(a.fence_m[i][0] - fence[i][0], a.fence_m[i][1] - fence[i][1]), 0.01) << heading << " " << i;
    ASSERT_EQ(a.keep_out_prisms.size(), 1u);
    for (std::size_t i = 0; i < crane.size(); ++i)
      EXPECT_LT(std::hypot(a.keep_out_prisms[0].polygon[i][0] - crane[i][0], a.keep_out_prisms[0].polygon[i][1] - crane[i][1]), 0.01);
    EXPECT_EQ(a.keep_out_prisms[0].floor_m, -2.0);
    EXPECT_EQ(*a.ceiling_m, 120.0);
    std::vector<std::string> problems;
    a.validate(problems);
    EXPECT_TRUE(problems.empty());
    // Merged into a config that has its own keep-out box; a second fence is refused.
    Airspace config;
    config.keep_out_boxes_m = {{0, 0, 0, 1, 1, 1}};
    io::merge_airspace(config, a, "site.geojson");
    EXPECT_EQ(config.keep_out_prisms.size(), 1u);
    EXPECT_EQ(config.keep_out_boxes_m.size(), 1u);
    EXPECT_THROW(io::merge_airspace(config, a, "site.geojson"), InputError);
  }
}

TEST(AirspaceGeojson, MalformedFeaturesAreNamed) {
  const json square = {{8.545, 47.397}, {8.546, 47.397}, {8.546, 47.398}, {8.545, 47.398}, {8.545, 47.397}};
  const json open = {{8.545, 47.397}, {8.546, 47.397}, {8.546, 47.398}, {8.545, 47.398}};
  const json bow = {{8.545, 47.397}, {8.546, 47.398}, {8.546, 47.397}, {8.545, 47.3985}, {8.545, 47.397}};
  const auto collection = [](const json& f) { return json{{"type", "FeatureCollection"}, {"features", {f}}}; };
  const auto poly = [](const json& ring) { return json{{"type", "Polygon"}, {"coordinates", {ring}}}; };
  const json keep = {{"kind", "keep_out"}, {"name", "crane"}, {"floor_m", 0}, {"ceiling_m", 30}};
  for (const auto& [doc, parts] : std::vector<std::pair<json, std::vector<std::string>>>{
           {collection(feature(poly(open), keep)), {"features[0] (\"crane\")", "open ring"}},
           {collection(feature(poly(bow), keep)), {"features[0] (\"crane\")", "crosses itself"}},
           {collection(feature(poly(square), {{"kind", "keep_out"}, {"floor_m", 0}})), {"features[0]", "has no ceiling_m"}},
           {collection(feature(poly(square), {{"kind", "tree"}})), {"features[0]", "kind must be"}},
           {collection(feature({{"type", "Point"}, {"coordinates", {8.5, 47.3}}}, keep)), {"Polygon or MultiPolygon", "\"Point\""}},
           {collection(feature({{"type", "Polygon"}, {"coordinates", {square, square}}}, keep)), {"hole"}},
           {json{{"type", "FeatureCollection"},
                 {"features", {feature(poly(square), {{"kind", "fence"}}), feature(poly(square), {{"kind", "fence"}})}}},
            {"features[1]", "second fence"}},
           {json::array(), {"site.geojson", "FeatureCollection"}}}) {
    const std::string m = error_of(doc);
    for (const auto& part : parts) EXPECT_NE(m.find(part), std::string::npos) << "missing \"" << part << "\" in: " << m;
    EXPECT_EQ(m.rfind("site.geojson", 0), 0u) << m;
  }
  EXPECT_THROW(io::airspace_georeference("", "", 90.0), InputError);
  EXPECT_THROW(io::airspace_georeference("47,8", "", 90.0), InputError);
  EXPECT_NO_THROW(io::airspace_georeference("", "32N", 90.0));
}

}  // namespace
}  // namespace fcplan
