#include "fcplan/core/units.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

namespace fcplan {
namespace {

std::string size_text(const Vec3& e, double scale) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g x %.4g x %.4g m", e.x() * scale, e.y() * scale, e.z() * scale);
  return buf;
}

}  // namespace

std::optional<std::string> units_problem(const Aabb& box) {
  const Vec3 e = box.extent();
  std::array<double, 3> s{e.x(), e.y(), e.z()};
  std::sort(s.begin(), s.end());
  if (!(s[2] > kUnitsMaxSpanM) && !(s[1] > kUnitsMaxSecondSpanM) && !(e.z() > kUnitsMaxHeightM)) return std::nullopt;
  std::string m = "the cloud spans " + size_text(e, 1.0) +
                  ", too large for a structure in metres: if the file is in centimetres, --scale 0.01 makes it " +
                  size_text(e, 0.01) + "; in millimetres, --scale 0.001 makes it " + size_text(e, 0.001) +
                  ". If it really is in metres, it is an area, not a structure: crop it to the structure to cover";
  return m;
}

}  // namespace fcplan
