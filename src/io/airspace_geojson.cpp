#include "fcplan/io/airspace_geojson.hpp"

#include <cmath>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "json_file.hpp"

namespace fcplan::io {
namespace {

using nlohmann::json;

// The plan-frame (x, y) of a geodetic position, at the height where the frame's z is 0 (a tangent
// plane's x, y shift with height away from its origin).
std::array<double, 2> plan_xy(const Georeference& georef, double lon, double lat) {
  const Vec3 first = georef.to_local({lat, lon, 0.0});
  const double h = georef.to_geodetic(Vec3(first.x(), first.y(), 0.0)).height_m;
  const Vec3 p = georef.to_local({lat, lon, h});
  return {p.x(), p.y()};
}

struct FeatureReader {
  const std::string& origin;
  const Georeference& georef;
  std::string key;  // "FILE: features[2] (\"crane\")"

  InputError error(const std::string& what) const { return InputError(key + ": " + what); }

  double height(const json& props, const char* name) const {
    if (!props.contains(name) || props[name].is_null())
      throw error(std::string("has no ") + name + "; a keep-out needs floor_m and ceiling_m (plan-frame heights, metres)");
    if (!props[name].is_number() || !std::isfinite(props[name].get<double>()))
      throw error(std::string(name) + " must be a number of metres, got " + props[name].dump());
    return props[name].get<double>();
  }

  // A Polygon's coordinates: one closed ring of [lon, lat] positions, no holes.
  Ring ring(const json& polygon, const std::string& where) const {
    if (!polygon.is_array() || polygon.empty()) throw error(where + " has no ring; give [[[lon, lat], ...]]");
    if (polygon.size() > 1)
      throw error(where + " has " + std::to_string(polygon.size() - 1) +
                  " hole(s); holes are not supported: give the outline, and a keep-out for the hole's inverse");
    Ring out;
    for (const json& p : polygon[0]) {
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
        throw error(where + " position " + std::to_string(out.size()) + " is not [lon, lat], got " + p.dump());
      const double lon = p[0].get<double>(), lat = p[1].get<double>();
      if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0))
        throw error(where + " position " + std::to_string(out.size()) + " [" + p[0].dump() + ", " + p[1].dump() +
                    "] is not [longitude, latitude] in degrees");
      out.push_back(plan_xy(georef, lon, lat));
    }
    // The checks on the positions as given: an open ring is open in degrees, not only after rounding.
    std::vector<std::string> problems;
    Ring given;
    for (const json& p : polygon[0]) given.push_back({p[0].get<double>(), p[1].get<double>()});
    validate_ring(given, where, problems);
    if (problems.empty()) {
      out.back() = out.front();  // the same position, the same point
      validate_ring(out, where + " (placed)", problems);
    }
    if (!problems.empty()) throw error(problems.front());
    return out;
  }
};

}  // namespace

Georeference airspace_georeference(const std::string& origin, const std::string& utm, double heading_deg) {
  if (origin.empty() == utm.empty())
    throw InputError("--airspace needs exactly one of --origin LAT,LON,ALT (the plan's local frame) or --utm ZONE "
                     "(a cloud in UTM coordinates): the frame that places the file's longitudes and latitudes");
  if (!utm.empty()) return Georeference::utm(parse_utm_zone(utm), Vec3::Zero());
  std::stringstream s(origin);
  std::string cell;
  std::vector<double> v;
  while (std::getline(s, cell, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(cell, &used));
      if (used != cell.size() || !std::isfinite(v.back())) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      throw InputError("--origin \"" + origin + "\": \"" + cell + "\" is not a number; expected LAT,LON,ALT");
    }
  }
  if (v.size() != 3 || std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0)
    throw InputError("--origin \"" + origin + "\": expected LAT,LON,ALT (degrees, degrees, ellipsoidal metres)");
  return Georeference::local_tangent({v[0], v[1], v[2]}, heading_deg);
}

Airspace airspace_from_geojson(const json& doc, const std::string& origin, const Georeference& georef) {
  std::vector<json> features;
  if (doc.is_object() && doc.value("type", "") == "FeatureCollection" && doc.contains("features") &&
      doc["features"].is_array())
    features.assign(doc["features"].begin(), doc["features"].end());
  else if (doc.is_object() && doc.value("type", "") == "Feature")
    features.push_back(doc);
  else
    throw InputError(origin + ": expected a GeoJSON FeatureCollection or Feature of Polygon / MultiPolygon geometries");
  Airspace out;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& f = features[i];
    const json props = f.is_object() && f.contains("properties") && f["properties"].is_object() ? f["properties"] : json::object();
    std::string key = origin + ": features[" + std::to_string(i) + "]";
    if (props.contains("name") && props["name"].is_string()) key += " (\"" + props["name"].get<std::string>() + "\")";
    const FeatureReader r{origin, georef, key};
    const json geometry = f.is_object() && f.contains("geometry") ? f["geometry"] : json();
    const std::string type = geometry.is_object() ? geometry.value("type", "") : "";
    if ((type != "Polygon" && type != "MultiPolygon") || !geometry.contains("coordinates"))
      throw r.error("geometry must be a Polygon or MultiPolygon with coordinates, got " +
                    (type.empty() ? std::string("none") : "\"" + type + "\""));
    std::vector<json> polygons;
    if (type == "Polygon") polygons.push_back(geometry["coordinates"]);
    else if (geometry["coordinates"].is_array()) polygons.assign(geometry["coordinates"].begin(), geometry["coordinates"].end());
    const std::string kind = props.contains("kind") && props["kind"].is_string() ? props["kind"].get<std::string>() : "";
    if (kind == "keep_out") {
      const double floor = r.height(props, "floor_m"), ceiling = r.height(props, "ceiling_m");
      if (!(floor < ceiling)) throw r.error("floor_m = " + props["floor_m"].dump() + " is not below ceiling_m = " + props["ceiling_m"].dump());
      for (std::size_t k = 0; k < polygons.size(); ++k)
        out.keep_out_prisms.push_back({r.ring(polygons[k], type == "Polygon" ? "polygon" : "polygon " + std::to_string(k)), floor, ceiling});
    } else if (kind == "fence") {
      if (polygons.size() != 1) throw r.error("a fence is one polygon, got " + std::to_string(polygons.size()));
      if (!out.fence_m.empty()) throw r.error("is a second fence; the flight stays inside one fence: merge them into one outline");
      out.fence_m = r.ring(polygons[0], "polygon");
      if (props.contains("ceiling_m") && !props["ceiling_m"].is_null()) {
        out.ceiling_m = r.height(props, "ceiling_m");
        if (!(*out.ceiling_m > 0.0)) throw r.error("ceiling_m must be a height > 0 above home, got " + props["ceiling_m"].dump());
      }
    } else {
      throw r.error("properties.kind must be \"keep_out\" or \"fence\", got " + (props.contains("kind") ? props["kind"].dump() : std::string("none")));
    }
  }
  return out;
}

Airspace read_airspace_geojson(const std::filesystem::path& path, const Georeference& georef) {
  return airspace_from_geojson(detail::read_json_file(path), path.string(), georef);
}

void merge_airspace(Airspace& into, const Airspace& extra, const std::string& origin) {
  into.keep_out_boxes_m.insert(into.keep_out_boxes_m.end(), extra.keep_out_boxes_m.begin(), extra.keep_out_boxes_m.end());
  into.keep_out_prisms.insert(into.keep_out_prisms.end(), extra.keep_out_prisms.begin(), extra.keep_out_prisms.end());
  if (!extra.fence_m.empty()) {
    if (!into.fence_m.empty())
      throw InputError(origin + ": has a fence and the config's airspace.fence_m is set too; keep one fence");
    into.fence_m = extra.fence_m;
  }
  if (extra.ceiling_m) {
    if (into.ceiling_m)
      throw InputError(origin + ": its fence has a ceiling_m and the config's airspace.ceiling_m is set too; keep one");
    into.ceiling_m = extra.ceiling_m;
  }
}

}  // namespace fcplan::io
