#include "fcplan/io/plan_files.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"

namespace fcplan::io {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream s(line);
  while (std::getline(s, cur, sep)) out.push_back(trim(cur));
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

std::ifstream open_or_throw(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open; check the path");
  return in;
}

double parse_number(const std::string& text, const std::string& path, int line, const std::string& column) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || text.empty())
    throw InputError(path + ":" + std::to_string(line) + ": column \"" + column + "\" is not a number: \"" + text + "\"");
  if (!std::isfinite(v))
    throw InputError(path + ":" + std::to_string(line) + ": column \"" + column + "\" is not finite: \"" + text + "\"");
  return v;
}

// A CSV file with a header naming the columns; calls row(values) per data line, the values of the
// required columns then of the optional ones (0 where the file lacks an optional column).
template <class RowFn>
void read_csv(const std::string& path, const std::vector<std::string>& required, RowFn&& row,
              const std::vector<std::string>& optional = {}) {
  std::ifstream in = open_or_throw(path);
  std::string line;
  int line_no = 0;
  std::vector<int> col_of;
  std::size_t ncols = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto cells = split(trim(line), ',');
    if (col_of.empty()) {
      std::map<std::string, int> index;
      for (std::size_t i = 0; i < cells.size(); ++i) index[cells[i]] = static_cast<int>(i);
      std::string missing;
      for (const auto& r : required) {
        if (!index.count(r)) missing += (missing.empty() ? "" : ", ") + r;
        col_of.push_back(index.count(r) ? index[r] : -1);
      }
      if (!missing.empty()) {
        std::string expect;
        for (const auto& r : required) expect += (expect.empty() ? "" : ",") + r;
        throw InputError(path + ":" + std::to_string(line_no) + ": header lacks column(s) " + missing +
                         "; expected a header with " + expect);
      }
      for (const auto& o : optional) col_of.push_back(index.count(o) ? index[o] : -1);
      ncols = cells.size();
      continue;
    }
    if (cells.size() != ncols)
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                       " values where the header has " + std::to_string(ncols));
    std::vector<double> values(required.size() + optional.size(), 0.0);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (col_of[k] >= 0)
        values[k] = parse_number(cells[col_of[k]], path, line_no, k < required.size() ? required[k] : optional[k - required.size()]);
    row(values, line_no);
  }
  if (col_of.empty()) throw InputError(path + ": empty file; expected a CSV header line and rows");
}

std::string fmt(double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  return std::string(buf, p);
}

int as_int(double v, const std::string& path, int line, const std::string& column) {
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw InputError(path + ":" + std::to_string(line) + ": column \"" + column + "\" must be a whole number");
  return static_cast<int>(v);
}

}  // namespace

std::vector<ViewpointRow> read_viewpoints_csv(const std::string& path) {
  std::vector<ViewpointRow> out;
  // subspace is optional: viewpoints from another tool have none (0 then).
  read_csv(
      path, {"x", "y", "z", "pitch", "yaw"},
      [&](const std::vector<double>& v, int line) {
        ViewpointRow r;
        r.pose.position = Vec3(v[0], v[1], v[2]);
        r.pose.pitch_rad = v[3];
        r.pose.yaw_rad = v[4];
        r.subspace = as_int(v[5], path, line, "subspace");
        out.push_back(r);
      },
      {"subspace"});
  return out;
}

void write_viewpoints_csv(const std::string& path, const std::vector<ViewpointRow>& rows) {
  std::string s = "x,y,z,pitch,yaw,subspace\n";
  for (const auto& r : rows)
    s += fmt(r.pose.position.x()) + "," + fmt(r.pose.position.y()) + "," + fmt(r.pose.position.z()) + "," +
         fmt(r.pose.pitch_rad) + "," + fmt(wrap_angle(r.pose.yaw_rad)) + "," + std::to_string(r.subspace) + "\n";
  write_text_file(path, s);
}

std::vector<Waypoint> read_path_csv(const std::string& path) {
  std::vector<Waypoint> out;
  read_csv(path, {"x", "y", "z", "pitch", "yaw", "viewpoint"}, [&](const std::vector<double>& v, int line) {
    Waypoint w;
    w.pose.position = Vec3(v[0], v[1], v[2]);
    w.pose.pitch_rad = v[3];
    w.pose.yaw_rad = v[4];
    w.viewpoint = as_int(v[5], path, line, "viewpoint");
    out.push_back(w);
  });
  return out;
}

void write_path_csv(const std::string& path, const std::vector<Waypoint>& waypoints) {
  std::string s = "x,y,z,pitch,yaw,viewpoint\n";
  for (const auto& w : waypoints)
    s += fmt(w.pose.position.x()) + "," + fmt(w.pose.position.y()) + "," + fmt(w.pose.position.z()) + "," +
         fmt(w.pose.pitch_rad) + "," + fmt(wrap_angle(w.pose.yaw_rad)) + "," + std::to_string(w.viewpoint) + "\n";
  write_text_file(path, s);
}

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path) {
  std::vector<TrajectorySample> out;
  // Velocities are optional: a pose track from another tool has none (zero then).
  read_csv(
      path, {"t", "x", "y", "z", "pitch", "yaw"},
      [&](const std::vector<double>& v, int) {
        TrajectorySample s;
        s.t_s = v[0];
        s.pose.position = Vec3(v[1], v[2], v[3]);
        s.pose.pitch_rad = v[4];
        s.pose.yaw_rad = v[5];
        s.velocity_mps = Vec3(v[6], v[7], v[8]);
        out.push_back(s);
      },
      {"vx", "vy", "vz"});
  return out;
}

void write_trajectory_csv(const std::string& path, const std::vector<TrajectorySample>& samples) {
  std::string s = "t,x,y,z,pitch,yaw,vx,vy,vz\n";
  s.reserve(samples.size() * 80);
  for (const auto& r : samples)
    s += fmt(r.t_s) + "," + fmt(r.pose.position.x()) + "," + fmt(r.pose.position.y()) + "," +
         fmt(r.pose.position.z()) + "," + fmt(r.pose.pitch_rad) + "," + fmt(wrap_angle(r.pose.yaw_rad)) + "," +
         fmt(r.velocity_mps.x()) + "," + fmt(r.velocity_mps.y()) + "," + fmt(r.velocity_mps.z()) + "\n";
  write_text_file(path, s);
}

std::vector<PhotoRow> read_photos_csv(const std::string& path) {
  std::vector<PhotoRow> out;
  read_csv(path, {"t", "x", "y", "z", "pitch", "yaw", "viewpoint"}, [&](const std::vector<double>& v, int line) {
    PhotoRow r;
    r.t_s = v[0];
    r.pose.position = Vec3(v[1], v[2], v[3]);
    r.pose.pitch_rad = v[4];
    r.pose.yaw_rad = v[5];
    r.viewpoint = as_int(v[6], path, line, "viewpoint");
    if (r.viewpoint < -1)
      throw InputError(path + ":" + std::to_string(line) + ": column \"viewpoint\" must be a viewpoints.csv row or -1");
    if (!out.empty() && r.t_s < out.back().t_s)
      throw InputError(path + ":" + std::to_string(line) + ": t = " + fmt(r.t_s) + " is earlier than the row before (" +
                       fmt(out.back().t_s) + "); photos.csv must be in time order");
    out.push_back(r);
  });
  return out;
}

void write_photos_csv(const std::string& path, const std::vector<PhotoRow>& rows) {
  std::string s = "t,x,y,z,pitch,yaw,viewpoint\n";
  for (const auto& r : rows)
    s += fmt(r.t_s) + "," + fmt(r.pose.position.x()) + "," + fmt(r.pose.position.y()) + "," + fmt(r.pose.position.z()) +
         "," + fmt(r.pose.pitch_rad) + "," + fmt(wrap_angle(r.pose.yaw_rad)) + "," + std::to_string(r.viewpoint) + "\n";
  write_text_file(path, s);
}

std::vector<UnseenRow> read_unseen_csv(const std::string& path) {
  std::vector<UnseenRow> out;
  read_csv(path, {"point", "x", "y", "z", "reason"}, [&](const std::vector<double>& v, int line) {
    UnseenRow r;
    const int point = as_int(v[0], path, line, "point");
    if (point < 0) throw InputError(path + ":" + std::to_string(line) + ": column \"point\" must be a point index (>= 0)");
    r.point = static_cast<std::uint32_t>(point);
    r.position = Vec3(v[1], v[2], v[3]);
    r.reason = as_int(v[4], path, line, "reason");
    if (r.reason < 0 || r.reason > 5)
      throw InputError(path + ":" + std::to_string(line) + ": column \"reason\" must be 0 to 5 (not_chosen, gimbal, "
                       "clearance, airspace, enclosed, occluded_everywhere), got " + std::to_string(r.reason));
    out.push_back(r);
  });
  return out;
}

void write_unseen_csv(const std::string& path, const std::vector<UnseenRow>& rows) {
  std::string s = "point,x,y,z,reason\n";
  for (const auto& r : rows)
    s += std::to_string(r.point) + "," + fmt(r.position.x()) + "," + fmt(r.position.y()) + "," + fmt(r.position.z()) +
         "," + std::to_string(r.reason) + "\n";
  write_text_file(path, s);
}

std::vector<TimedPose> read_fcplanner_trajectory(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  std::vector<TimedPose> out;
  std::string line;
  int line_no = 0;
  static const char* keys[] = {"TIMESTAMP", "X", "Y", "Z", "PITCH", "YAW"};
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto cells = split(trim(line), ',');
    if (cells.size() != 6)
      throw InputError(path + ":" + std::to_string(line_no) +
                       ": expected \"TIMESTAMP: t, X: x, Y: y, Z: z, PITCH: p, YAW: y\"");
    double v[6];
    for (int k = 0; k < 6; ++k) {
      const auto colon = cells[k].find(':');
      if (colon == std::string::npos || trim(cells[k].substr(0, colon)) != keys[k])
        throw InputError(path + ":" + std::to_string(line_no) + ": field " + std::to_string(k + 1) +
                         " should be \"" + keys[k] + ": value\"");
      v[k] = parse_number(trim(cells[k].substr(colon + 1)), path, line_no, keys[k]);
    }
    TimedPose p;
    p.t_s = v[0];
    p.pose.position = Vec3(v[1], v[2], v[3]);
    p.pose.pitch_rad = v[4];
    p.pose.yaw_rad = v[5];
    out.push_back(p);
  }
  if (out.empty()) throw InputError(path + ": no trajectory samples");
  return out;
}

std::vector<TimedPose> read_any_trajectory(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  std::string first;
  while (std::getline(in, first) && trim(first).empty()) {
  }
  if (trim(first).rfind("TIMESTAMP", 0) == 0) return read_fcplanner_trajectory(path);
  std::vector<TimedPose> out;
  for (const auto& s : read_trajectory_csv(path)) out.push_back({s.t_s, s.pose});
  return out;
}

}  // namespace fcplan::io
