// Georeferencing a plan: from the planner's local metric frame to WGS84 and back.
//
// Two kinds of local frame:
//  - local tangent plane: the user gives the geodetic position of the local origin (latitude,
//    longitude, ellipsoidal height) and the heading of local +x (degrees clockwise from true north;
//    90 = east, so the default frame is ENU: +x east, +y north, z up);
//  - UTM: the cloud was in projected coordinates (easting, northing, height) and the reader moved it
//    by `offset_m` (SurfaceCloud::offset_m); local + offset = UTM easting/northing/height.
// All geodesy goes through GeographicLib (LocalCartesian, UTMUPS, Geodesic on WGS84); nothing here
// is a hand-rolled formula. Heights are ellipsoidal (WGS84), never geoid (AMSL) heights.
#pragma once

#include <memory>
#include <string>

#include "fcplan/core/types.hpp"

namespace fcplan::io {

struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  // above the WGS84 ellipsoid
};

// A UTM zone as written by users: "48N", "33s", "7N". Throws InputError naming the text otherwise.
struct UtmZone {
  int zone = 0;        // 1..60
  bool north = true;
};
UtmZone parse_utm_zone(const std::string& text);

class Georeference {
 public:
  // A local tangent frame at `origin` whose +x points `x_heading_deg` clockwise from north
  // (+y is 90 degrees counter-clockwise of +x, z is up along the origin's ellipsoid normal).
  static Georeference local_tangent(const GeoPoint& origin, double x_heading_deg = 90.0);
  // Local coordinates + `offset_m` are UTM (easting, northing, ellipsoidal height) in `zone`.
  static Georeference utm(const UtmZone& zone, const Vec3& offset_m);

  GeoPoint to_geodetic(const Vec3& local_m) const;
  Vec3 to_local(const GeoPoint& geo) const;

  // The true heading (degrees clockwise from north, in [0, 360)) of the horizontal direction with
  // planner yaw `yaw_rad` (counter-clockwise from local +x) at `local_m`. Computed as the geodesic
  // azimuth towards a point 1 m along that direction, so it includes the meridian convergence of
  // UTM and of the tangent plane away from its origin.
  double heading_deg(const Vec3& local_m, double yaw_rad) const;
  // The inverse: the planner yaw at `local_m` of a true heading (for reading missions back).
  double yaw_rad(const Vec3& local_m, double heading_deg) const;

  std::string describe() const;  // "local tangent at 47.1, 8.2, 400 m, +x heading 90 deg" or "UTM 32N ..."

  Georeference(const Georeference&);
  Georeference& operator=(const Georeference&);
  Georeference(Georeference&&) noexcept;
  Georeference& operator=(Georeference&&) noexcept;
  ~Georeference();

 private:
  struct Impl;
  explicit Georeference(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The local north-east-down frame at `origin` (a tangent plane on the WGS84 ellipsoid), the frame of
// PX4's and ArduPilot's local position setpoints when `origin` is where the vehicle was armed.
class NedFrame {
 public:
  explicit NedFrame(const GeoPoint& origin);
  Vec3 ned(const GeoPoint& p) const;        // metres north, east, down of the origin
  GeoPoint geodetic(const Vec3& ned) const;

  NedFrame(const NedFrame&);
  NedFrame& operator=(const NedFrame&);
  ~NedFrame();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Wraps degrees into [0, 360).
double wrap_heading_deg(double deg);

}  // namespace fcplan::io
