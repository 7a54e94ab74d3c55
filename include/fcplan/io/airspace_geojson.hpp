// `fcplan plan --airspace FILE.geojson`: the airspace (core/airspace.hpp) in geodetic coordinates.
//
// The file is GeoJSON (RFC 7946): a FeatureCollection, or one Feature, of Polygon or MultiPolygon
// geometries with [longitude, latitude] positions on WGS84. Each feature's properties:
//   kind: "keep_out" | "fence";
//   a keep-out: floor_m and ceiling_m, heights in the plan frame (z, as airspace.keep_out_prisms);
//     each polygon of a MultiPolygon is a prism of its own;
//   a fence: one polygon; ceiling_m optional, a height above home (as airspace.ceiling_m).
// Rings are closed (RFC 7946 3.1.6); holes are refused (a keep-out inside the fence says the same).
// The file is placed with the frame the plan's coordinates are in: --origin LAT,LON,ALT (a local
// tangent frame, +x towards --heading) or --utm ZONE (a cloud in UTM coordinates), as export does.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "fcplan/core/airspace.hpp"
#include "fcplan/io/mission/georeference.hpp"

namespace fcplan::io {

// The frame of --origin "LAT,LON,ALT" (with +x `heading_deg` clockwise from north) or --utm "ZONE"
// (plan coordinates are UTM easting, northing, height); exactly one of them. InputError otherwise.
Georeference airspace_georeference(const std::string& origin, const std::string& utm, double heading_deg);

// The limits of a GeoJSON document, in the plan frame. Throws InputError naming `origin` (the file)
// and the feature ("features[2] (\"crane\")") with what is wrong: not a Polygon or MultiPolygon, an
// unknown kind, a missing height, an open or self-crossing ring, a hole, a second fence.
Airspace airspace_from_geojson(const nlohmann::json& doc, const std::string& origin, const Georeference& georef);
Airspace read_airspace_geojson(const std::filesystem::path& path, const Georeference& georef);

// Adds `extra` (a file's limits) to `into` (the config's): keep-outs appended; the fence and the
// ceiling only when `into` has none (InputError naming `origin` otherwise: one fence, one ceiling).
void merge_airspace(Airspace& into, const Airspace& extra, const std::string& origin);

}  // namespace fcplan::io
