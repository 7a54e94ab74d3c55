#include "fcplan/io/mission/kml.hpp"

#include <cmath>

#include "fcplan/io/output_dir.hpp"
#include "xml_writer.hpp"

namespace fcplan::io {
namespace {

using detail::num;

std::string coord(const GeoPoint& g, double height) {
  return num(g.lon_deg, 10) + "," + num(g.lat_deg, 10) + "," + num(height, 3);
}

}  // namespace

std::string kml_document(const Mission& m, const KmlOptions& o) {
  const auto height = [&](const GeoPoint& g, double rel) { return o.absolute ? g.height_m : rel; };
  const std::string mode = o.absolute ? "absolute" : "relativeToGround";
  detail::XmlWriter x;
  x.open("kml", "xmlns=\"http://www.opengis.net/kml/2.2\"");
  x.open("Document");
  x.leaf("name", "fcplan mission");
  std::string about = m.georeference;
  if (!m.ends_at_home) about.append("; WARNING: the path does not return home");
  x.leaf("description", about);
  x.open("Style", "id=\"path\"");
  x.open("LineStyle");
  x.leaf("color", "ff00a5ff");
  x.leaf("width", 3);
  x.close();
  x.close();

  // Takeoff climb, the path, and the landing when the path returns home.
  std::string coords = coord(m.home, height(m.home, 0.0));
  const auto add = [&](const GeoPoint& g, double rel) {
    coords += ' ';
    coords += coord(g, height(g, rel));
  };
  add(m.takeoff_top, m.takeoff_height_m);
  for (const auto& w : m.waypoints) add(w.geo, w.height_m);
  if (m.ends_at_home) add(m.home, 0.0);
  x.open("Placemark");
  x.leaf("name", "flight path");
  x.leaf("styleUrl", "#path");
  x.open("LineString");
  x.leaf("altitudeMode", mode);
  x.leaf("coordinates", coords);
  x.close();
  x.close();

  x.open("Placemark");
  x.leaf("name", "home");
  x.open("Point");
  x.leaf("altitudeMode", mode);
  x.leaf("coordinates", coord(m.home, height(m.home, 0.0)));
  x.close();
  x.close();

  // The airspace: each limit's outline at its ceiling, extruded down to the ground (KML extrudes to
  // the ground only: a keep-out's floor is in its description). A fence without a ceiling is drawn
  // at the flight's highest waypoint.
  if (!m.areas.empty()) {
    double top = m.takeoff_height_m;
    for (const auto& w : m.waypoints) top = std::max(top, w.height_m);
    x.open("Style", "id=\"keep_out\"");
    x.open("LineStyle");
    x.leaf("color", "ff0000ff");
    x.close();
    x.open("PolyStyle");
    x.leaf("color", "600000ff");
    x.close();
    x.close();
    x.open("Style", "id=\"fence\"");
    x.open("LineStyle");
    x.leaf("color", "ff00ff00");
    x.leaf("width", 2);
    x.close();
    x.open("PolyStyle");
    x.leaf("fill", 0);
    x.close();
    x.close();
    x.open("Folder");
    x.leaf("name", "airspace");
    for (const MissionArea& a : m.areas) {
      const double ceiling = a.ceiling_height_m.value_or(top);
      x.open("Placemark");
      x.leaf("name", a.name);
      x.leaf("description", std::string(a.inclusion ? "fence: the flight stays inside" : "keep-out") + ", " +
                                (a.floor_height_m ? "from " + num(*a.floor_height_m, 2) + " m " : "") + "up to " +
                                num(ceiling, 2) + " m above home" + (a.ceiling_height_m ? "" : " (drawn at the flight's top)"));
      x.leaf("styleUrl", a.inclusion ? "#fence" : "#keep_out");
      x.open("Polygon");
      x.leaf("extrude", 1);
      x.leaf("altitudeMode", mode);
      x.open("outerBoundaryIs");
      x.open("LinearRing");
      std::string ring;
      for (std::size_t i = 0; i <= a.ring.size(); ++i) {
        const GeoPoint& g = a.ring[i % a.ring.size()];
        if (i) ring += ' ';
        ring += coord(g, height(GeoPoint{g.lat_deg, g.lon_deg, m.home.height_m + ceiling}, ceiling));
      }
      x.leaf("coordinates", ring);
      x.close();
      x.close();
      x.close();
      x.close();
    }
    x.close();
  }

  x.open("Folder");
  x.leaf("name", "viewpoints");
  for (const auto& w : m.waypoints) {
    if (w.photo < 0) continue;
    x.open("Placemark");
    x.leaf("name", w.viewpoint >= 0 ? "viewpoint " + std::to_string(w.viewpoint) : "photo " + std::to_string(w.photo));
    x.leaf("description", "heading " + num(w.heading_deg, 1) + " deg, gimbal pitch " + num(w.gimbal_pitch_deg, 1) +
                              " deg" + (std::abs(w.gimbal_command_deg - w.gimbal_pitch_deg) > kGimbalSlackDeg ? " (gimbal limit: " +
                              num(w.gimbal_command_deg, 1) + " deg)" : "") + ", " + num(w.height_m, 2) +
                              " m above home" + (w.path_row >= 0 ? ", path row " + std::to_string(w.path_row)
                                                                   : ", t = " + num(w.t_s, 1) + " s"));
    x.open("Point");
    x.leaf("altitudeMode", mode);
    x.leaf("coordinates", coord(w.geo, height(w.geo, w.height_m)));
    x.close();
    x.close();
  }
  return x.finish();
}

void write_kml(const std::filesystem::path& path, const std::string& kml) { write_text_file(path, kml); }

}  // namespace fcplan::io
