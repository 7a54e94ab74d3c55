// Georeferencing through GeographicLib (C. F. F. Karney, "Algorithms for geodesics", 2013, and the
// library's LocalCartesian / UTMUPS classes). No geodesy formula is written here by hand.
#include "fcplan/io/mission/georeference.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cctype>
#include <cmath>
#include <optional>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan::io {

struct Georeference::Impl {
  // Local tangent frame.
  std::optional<GeographicLib::LocalCartesian> tangent;
  GeoPoint origin;
  double x_heading_deg = 90.0;
  // UTM.
  UtmZone zone;
  Vec3 offset_m = Vec3::Zero();

  // Local (x, y) -> east/north of the tangent plane: +x has bearing H, so its unit vector in
  // (east, north) is (sin H, cos H); +y is 90 degrees counter-clockwise of it: (-cos H, sin H).
  void local_to_en(double x, double y, double& e, double& n) const {
    const double h = deg2rad(x_heading_deg);
    e = x * std::sin(h) - y * std::cos(h);
    n = x * std::cos(h) + y * std::sin(h);
  }
  void en_to_local(double e, double n, double& x, double& y) const {
    const double h = deg2rad(x_heading_deg);
    x = e * std::sin(h) + n * std::cos(h);
    y = -e * std::cos(h) + n * std::sin(h);
  }
};

UtmZone parse_utm_zone(const std::string& text) {
  std::string t;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) t += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto bad = [&] {
    return InputError("--utm \"" + text + "\": expected a UTM zone number 1..60 and a hemisphere letter, e.g. 48N or 33S");
  };
  if (t.size() < 2 || (t.back() != 'N' && t.back() != 'S')) throw bad();
  const std::string digits = t.substr(0, t.size() - 1);
  if (digits.empty() || digits.size() > 2) throw bad();
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) throw bad();
  UtmZone z;
  z.zone = std::stoi(digits);
  z.north = t.back() == 'N';
  if (z.zone < GeographicLib::UTMUPS::MINUTMZONE || z.zone > GeographicLib::UTMUPS::MAXUTMZONE) throw bad();
  return z;
}

double wrap_heading_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

Georeference::Georeference(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Georeference::Georeference(const Georeference& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Georeference& Georeference::operator=(const Georeference& o) {
  impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
Georeference::Georeference(Georeference&&) noexcept = default;
Georeference& Georeference::operator=(Georeference&&) noexcept = default;
Georeference::~Georeference() = default;

Georeference Georeference::local_tangent(const GeoPoint& origin, double x_heading_deg) {
  if (!(std::abs(origin.lat_deg) <= 90.0) || !(std::abs(origin.lon_deg) <= 180.0) || !std::isfinite(origin.height_m))
    throw InputError("--origin: latitude must be in [-90, 90] and longitude in [-180, 180] degrees, height finite");
  if (!std::isfinite(x_heading_deg)) throw InputError("--heading must be a finite number of degrees");
  auto impl = std::make_unique<Impl>();
  impl->tangent.emplace(origin.lat_deg, origin.lon_deg, origin.height_m, GeographicLib::Geocentric::WGS84());
  impl->origin = origin;
  impl->x_heading_deg = x_heading_deg;
  return Georeference(std::move(impl));
}

Georeference Georeference::utm(const UtmZone& zone, const Vec3& offset_m) {
  auto impl = std::make_unique<Impl>();
  impl->zone = zone;
  impl->offset_m = offset_m;
  return Georeference(std::move(impl));
}

GeoPoint Georeference::to_geodetic(const Vec3& p) const {
  GeoPoint g;
  if (impl_->tangent) {
    double e = 0, n = 0;
    impl_->local_to_en(p.x(), p.y(), e, n);
    impl_->tangent->Reverse(e, n, p.z(), g.lat_deg, g.lon_deg, g.height_m);
    return g;
  }
  const Vec3 q = p + impl_->offset_m;
  try {
    GeographicLib::UTMUPS::Reverse(impl_->zone.zone, impl_->zone.north, q.x(), q.y(), g.lat_deg, g.lon_deg);
  } catch (const GeographicLib::GeographicErr& e) {
    throw InputError("UTM easting/northing (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) +
                     ") is outside zone " + std::to_string(impl_->zone.zone) + ": " + e.what() +
                     "; check --utm and the cloud offset");
  }
  g.height_m = q.z();
  return g;
}

Vec3 Georeference::to_local(const GeoPoint& g) const {
  if (impl_->tangent) {
    double e = 0, n = 0, u = 0;
    impl_->tangent->Forward(g.lat_deg, g.lon_deg, g.height_m, e, n, u);
    double x = 0, y = 0;
    impl_->en_to_local(e, n, x, y);
    return Vec3(x, y, u);
  }
  int zone = 0;
  bool north = true;
  double x = 0, y = 0, gamma = 0, k = 0;
  GeographicLib::UTMUPS::Forward(g.lat_deg, g.lon_deg, zone, north, x, y, gamma, k, impl_->zone.zone);
  // Forward returns the southern hemisphere with false northing; keep the user's hemisphere.
  if (north != impl_->zone.north) y += impl_->zone.north ? -GeographicLib::UTMUPS::UTMShift() : GeographicLib::UTMUPS::UTMShift();
  return Vec3(x, y, g.height_m) - impl_->offset_m;
}

double Georeference::heading_deg(const Vec3& p, double yaw_rad) const {
  const GeoPoint a = to_geodetic(p);
  const GeoPoint b = to_geodetic(p + Vec3(std::cos(yaw_rad), std::sin(yaw_rad), 0.0));
  double s12 = 0, azi1 = 0, azi2 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s12, azi1, azi2);
  return wrap_heading_deg(azi1);
}

double Georeference::yaw_rad(const Vec3& p, double heading) const {
  // heading(yaw) is heading(0) - yaw up to a correction that hardly depends on yaw; a few
  // fixed-point steps converge to well below a microradian.
  double yaw = deg2rad(heading_deg(p, 0.0) - heading);
  for (int i = 0; i < 4; ++i) {
    const double err_deg = std::remainder(heading_deg(p, yaw) - heading, 360.0);
    yaw += deg2rad(err_deg);
  }
  return wrap_angle(yaw);
}

struct NedFrame::Impl {
  GeographicLib::LocalCartesian tangent;
};

NedFrame::NedFrame(const GeoPoint& origin)
    : impl_(std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.lat_deg, origin.lon_deg, origin.height_m,
                                                                       GeographicLib::Geocentric::WGS84())})) {}
NedFrame::NedFrame(const NedFrame& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
NedFrame& NedFrame::operator=(const NedFrame& o) {
  impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
NedFrame::~NedFrame() = default;

Vec3 NedFrame::ned(const GeoPoint& p) const {
  double e = 0, n = 0, u = 0;
  impl_->tangent.Forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
  return Vec3(n, e, -u);
}

GeoPoint NedFrame::geodetic(const Vec3& ned) const {
  GeoPoint g;
  impl_->tangent.Reverse(ned.y(), ned.x(), -ned.z(), g.lat_deg, g.lon_deg, g.height_m);
  return g;
}

std::string Georeference::describe() const {
  std::ostringstream s;
  s.precision(10);
  if (impl_->tangent)
    s << "local tangent frame at lat " << impl_->origin.lat_deg << ", lon " << impl_->origin.lon_deg << ", height "
      << impl_->origin.height_m << " m, +x heading " << impl_->x_heading_deg << " deg";
  else
    s << "UTM zone " << impl_->zone.zone << (impl_->zone.north ? "N" : "S") << ", local + offset ("
      << impl_->offset_m.x() << ", " << impl_->offset_m.y() << ", " << impl_->offset_m.z() << ") m";
  return s.str();
}

}  // namespace fcplan::io
