#include "fcplan/io/view_html.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "view_template.hpp"

namespace fcplan::io {
namespace {

using json = nlohmann::json;

// The marker in viewer/src/index.html where the data goes (viewer/build.mjs checks it is there once).
constexpr std::string_view kDataMarker = "/*@FCPLAN_VIEW_DATA@*/";

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 | std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// A typed array for the page: 4-byte little-endian words, whatever the machine's byte order.
class Packed {
 public:
  explicit Packed(const char* dtype) : dtype_(dtype) {}
  void add(std::uint32_t w) {
    for (int k = 0; k < 4; ++k) bytes_ += static_cast<char>((w >> (8 * k)) & 0xFF);
  }
  void add_f32(double v) { add(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
  void add_i32(int v) { add(static_cast<std::uint32_t>(v)); }
  void add_vec(const Vec3& p) {
    for (int k = 0; k < 3; ++k) add_f32(p[k]);
  }
  json to_json() const { return {{"dtype", dtype_}, {"b64", base64(bytes_)}}; }

 private:
  const char* dtype_;
  std::string bytes_;
};

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError("view data: " + message);
}

template <class T>
void require_per(const std::vector<T>& v, std::size_t n, const char* field, const char* per) {
  require(v.empty() || v.size() == n, std::string(field) + " has " + std::to_string(v.size()) + " entries for " +
                                          std::to_string(n) + " " + per + "; give one per " + per + " or none");
}

void require_index(int i, std::size_t n, const char* field) {
  require(i >= 0 && static_cast<std::size_t>(i) < n,
          std::string(field) + " refers to index " + std::to_string(i) + " of " + std::to_string(n));
}

void require_rising(const std::vector<ViewData::Sample>& samples, const std::string& field) {
  for (std::size_t i = 1; i < samples.size(); ++i)
    require(samples[i].t_s >= samples[i - 1].t_s, field + " times must not decrease (sample " + std::to_string(i) + ")");
}

void validate(const ViewData& d) {
  require_per(d.point_subspace, d.points.size(), "point_subspace", "point");
  require_per(d.first_seen_s, d.points.size(), "first_seen_s", "point");
  require_per(d.photo_views, d.points.size(), "photo_views", "point");
  require_per(d.unseen_reason, d.points.size(), "unseen_reason", "point");
  for (std::uint8_t r : d.unseen_reason)
    require(r < kUnseenCauses || r == UnseenReasons::kSeen,
            "unseen_reason holds " + std::to_string(r) + "; give an UnseenCause or UnseenReasons::kSeen (255)");
  for (std::size_t i = 1; i < d.photos.size(); ++i)
    require(d.photos[i].t_s >= d.photos[i - 1].t_s, "photo times must not decrease (photo " + std::to_string(i) + ")");
  for (double t : d.first_seen_s) require(!std::isnan(t), "first_seen_s holds NaN; use +infinity for never seen");
  require(d.reconstruction_error_m.size() == d.reconstruction.size(),
          "reconstruction_error_m has " + std::to_string(d.reconstruction_error_m.size()) + " entries for " +
              std::to_string(d.reconstruction.size()) + " reconstructed points; give one per point");
  require_per(d.vertex_branch, d.skeleton_vertices.size(), "vertex_branch", "skeleton vertex");
  for (std::uint32_t i : d.airspace_only_points)
    require_index(static_cast<int>(std::min<std::uint32_t>(i, INT32_MAX)), d.points.size(), "airspace_only_points");
  for (const auto& [a, b] : d.skeleton_edges) {
    require_index(a, d.skeleton_vertices.size(), "skeleton_edges");
    require_index(b, d.skeleton_vertices.size(), "skeleton_edges");
  }
  for (int j : d.skeleton_joints) require_index(j, d.skeleton_vertices.size(), "skeleton_joints");
  for (const auto& w : d.path)
    if (w.viewpoint >= 0) require_index(w.viewpoint, d.viewpoints.size(), "path viewpoint");
  require_rising(d.trajectory, "trajectory");
  require(d.sorties.empty() || d.trajectory.empty(), "a plan of sorties has no whole-plan trajectory; give one or the other");
  for (const ViewData::Sortie& s : d.sorties) {
    const std::string name = "sortie " + std::to_string(s.id);
    require(s.id >= 1 && s.drone >= 1, name + ": id and drone count from 1 (drone " + std::to_string(s.drone) + ")");
    require(std::isfinite(s.start_s) && s.start_s >= 0.0 && std::isfinite(s.duration_s) && s.duration_s >= 0.0,
            name + ": start_s and duration_s must be finite and >= 0");
    require_rising(s.trajectory, name + " trajectory");
  }
}

json cloud_json(const ViewData& d) {
  Packed pos("f32"), sub("i32"), seen("f32"), views("u32"), why("u32");
  for (const Vec3& p : d.points) pos.add_vec(p);
  for (int s : d.point_subspace) sub.add_i32(s);
  for (double t : d.first_seen_s) seen.add_f32(t);  // +inf stays +inf in float32
  for (std::uint16_t v : d.photo_views) views.add(v);
  for (std::uint8_t r : d.unseen_reason) why.add(r);
  json j = {{"positions", pos.to_json()}};
  if (!d.point_subspace.empty()) j["subspace"] = sub.to_json();
  if (!d.first_seen_s.empty()) j["first_seen_s"] = seen.to_json();
  if (!d.photo_views.empty()) j["photo_views"] = views.to_json();
  if (!d.unseen_reason.empty()) {
    j["unseen_reason"] = why.to_json();
    json names = json::array();
    for (int c = 0; c < kUnseenCauses; ++c) names.push_back(unseen_cause_name(static_cast<UnseenCause>(c)));
    j["unseen_reason_names"] = names;  // the page's legend, in UnseenCause order
  }
  return j;
}

json reconstruction_json(const ViewData& d) {
  Packed pos("f32"), err("f32");
  for (const Vec3& p : d.reconstruction) pos.add_vec(p);
  for (double e : d.reconstruction_error_m) err.add_f32(e);
  return {{"positions", pos.to_json()}, {"error_m", err.to_json()}};
}

json skeleton_json(const ViewData& d) {
  Packed v("f32"), e("u32"), jt("u32"), br("i32");
  for (const Vec3& p : d.skeleton_vertices) v.add_vec(p);
  for (const auto& [a, b] : d.skeleton_edges) {
    e.add_i32(a);
    e.add_i32(b);
  }
  for (int j : d.skeleton_joints) jt.add_i32(j);
  for (int b : d.vertex_branch) br.add_i32(b);
  json j = {{"vertices", v.to_json()}, {"edges", e.to_json()}, {"joints", jt.to_json()}};
  if (!d.vertex_branch.empty()) j["branch"] = br.to_json();
  return j;
}

json viewpoints_json(const ViewData& d) {
  Packed poses("f32"), sub("i32"), seen("i32");
  bool any_seen = false;
  for (const auto& v : d.viewpoints) {
    poses.add_vec(v.pose.position);
    poses.add_f32(v.pose.pitch_rad);
    poses.add_f32(v.pose.yaw_rad);
    sub.add_i32(v.subspace);
    seen.add_i32(v.seen_points);
    any_seen = any_seen || v.seen_points >= 0;
  }
  json j = {{"poses", poses.to_json()}, {"subspace", sub.to_json()}};
  if (any_seen) j["seen_points"] = seen.to_json();
  return j;
}

json path_json(const ViewData& d) {
  Packed pos("f32"), vp("i32");
  for (const auto& w : d.path) {
    pos.add_vec(w.pose.position);
    vp.add_i32(w.viewpoint);
  }
  return {{"positions", pos.to_json()}, {"viewpoint", vp.to_json()}};
}

json trajectory_json(const std::vector<ViewData::Sample>& samples) {
  Packed t("f32"), pos("f32"), pitch("f32"), yaw("f32"), speed("f32");
  for (const auto& s : samples) {
    t.add_f32(s.t_s);
    pos.add_vec(s.pose.position);
    pitch.add_f32(s.pose.pitch_rad);
    yaw.add_f32(s.pose.yaw_rad);
    speed.add_f32(s.speed_mps);
  }
  return {{"t_s", t.to_json()}, {"positions", pos.to_json()}, {"pitch", pitch.to_json()},
          {"yaw", yaw.to_json()}, {"speed_mps", speed.to_json()}};
}

json sorties_json(const ViewData& d) {
  json out = json::array();
  for (const ViewData::Sortie& s : d.sorties)
    out.push_back({{"id", s.id}, {"drone", s.drone}, {"start_s", s.start_s}, {"duration_s", s.duration_s},
                   {"trajectory", trajectory_json(s.trajectory)}});
  return out;
}

json photos_json(const ViewData& d) {
  Packed t("f32"), pos("f32");
  for (const TimedPose& p : d.photos) {
    t.add_f32(p.t_s);
    pos.add_vec(p.pose.position);
  }
  return {{"t_s", t.to_json()}, {"positions", pos.to_json()}};
}

json airspace_json(const ViewData& d) {
  Packed only("u32"), edges("f32");
  for (std::uint32_t i : d.airspace_only_points) only.add_i32(static_cast<int>(i));
  for (const auto& [a, b] : d.airspace_edges) {
    edges.add_vec(a);
    edges.add_vec(b);
  }
  return {{"only_points", only.to_json()}, {"edges", edges.to_json()}};
}

// JSON that is safe inside a <script> element: '<' only occurs inside strings, where \u003c means
// the same, so no "</script>" or "<!--" can end the element early.
std::string script_safe(const json& j) {
  const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

void ViewData::set_camera(const CameraConfig& camera) {
  hfov_deg = camera.hfov();
  vfov_deg = camera.vfov();
  max_range_m = camera.range();
}

void ViewData::set_airspace(const Airspace& a, double home_z, const json& report) {
  airspace_edges.clear();
  airspace_only_points.clear();
  if (a.empty()) return;
  const Aabb cloud = points.empty() ? Aabb{Vec3::Zero(), Vec3::Zero()} : bounds_of(points);
  const double top = a.ceiling_m ? home_z + *a.ceiling_m : cloud.max.z();
  const auto ring_at = [&](const Ring& r, double z0, double z1) {
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const Vec3 p(r[i][0], r[i][1], 0.0), q(r[i + 1][0], r[i + 1][1], 0.0);
      airspace_edges.push_back({p + Vec3(0, 0, z0), q + Vec3(0, 0, z0)});
      if (!(z1 > z0)) continue;  // a flat ring (the ceiling)
      airspace_edges.push_back({p + Vec3(0, 0, z1), q + Vec3(0, 0, z1)});
      airspace_edges.push_back({p + Vec3(0, 0, z0), p + Vec3(0, 0, z1)});
    }
  };
  for (const auto& b : a.keep_out_boxes_m)
    ring_at({{b[0], b[1]}, {b[3], b[1]}, {b[3], b[4]}, {b[0], b[4]}, {b[0], b[1]}}, b[2], b[5]);
  for (const KeepOutPrism& p : a.keep_out_prisms) ring_at(p.polygon, p.floor_m, p.ceiling_m);
  Aabb over{cloud.min - Vec3::Constant(max_range_m), cloud.max + Vec3::Constant(max_range_m)};
  if (!a.fence_m.empty()) {
    ring_at(a.fence_m, cloud.min.z(), top);
    for (const auto& v : a.fence_m) {
      over.min = over.min.cwiseMin(Vec3(v[0], v[1], top));
      over.max = over.max.cwiseMax(Vec3(v[0], v[1], top));
    }
  }
  if (a.ceiling_m)
    ring_at({{over.min.x(), over.min.y()}, {over.max.x(), over.min.y()}, {over.max.x(), over.max.y()},
             {over.min.x(), over.max.y()}, {over.min.x(), over.min.y()}}, top, top);
  const json* idx = nullptr;
  if (report.is_object() && report.contains("airspace") && report["airspace"].is_object() &&
      report["airspace"].contains("seen_only_from_forbidden_point_indices"))
    idx = &report["airspace"]["seen_only_from_forbidden_point_indices"];
  if (idx && idx->is_array())
    for (const json& i : *idx)
      if (i.is_number_integer() && i.get<std::int64_t>() >= 0 && static_cast<std::uint64_t>(i.get<std::int64_t>()) < points.size())
        airspace_only_points.push_back(i.get<std::uint32_t>());
}

void ViewData::set_skeleton(const Skeleton& skeleton) {
  skeleton_vertices = skeleton.vertices;
  skeleton_edges = skeleton.edges;
  skeleton_joints = skeleton.joints;
  // A vertex takes the first branch through it; joints, shared by several branches, take none.
  vertex_branch.assign(skeleton.vertices.size(), -1);
  for (std::size_t b = skeleton.branches.size(); b-- > 0;)
    for (int v : skeleton.branches[b]) {
      require_index(v, skeleton.vertices.size(), "skeleton branch");
      vertex_branch[v] = static_cast<int>(b);
    }
  for (int j : skeleton.joints) {
    require_index(j, skeleton.vertices.size(), "skeleton joint");
    vertex_branch[j] = -1;
  }
}

std::string view_html(const ViewData& data) {
  validate(data);
  const std::string_view page = detail::view_template();
  const auto at = page.find(kDataMarker);
  if (page.empty() || at == std::string_view::npos)
    throw InputError("this fcplan was built without the viewer's page template (FCPLAN_BUILD_VIEWER=OFF or no node/npm); "
                     "rebuild with node and npm installed (scripts/setup.sh)");
  json j = {
      {"format", "fcplan-view"},
      {"version", 1},
      {"title", data.title},
      {"subtitle", data.subtitle},
      {"camera", {{"hfov_deg", data.hfov_deg}, {"vfov_deg", data.vfov_deg}, {"max_range_m", data.max_range_m}}},
      {"report", data.report},
      {"cloud", cloud_json(data)},
      {"skeleton", skeleton_json(data)},
      {"viewpoints", viewpoints_json(data)},
      {"path", path_json(data)},
      {"trajectory", trajectory_json(data.trajectory)},
  };
  if (!data.sorties.empty()) j["sorties"] = sorties_json(data);
  if (!data.reconstruction.empty()) j["reconstruction"] = reconstruction_json(data);
  if (!data.photos.empty()) j["photos"] = photos_json(data);
  if (!data.airspace_edges.empty() || !data.airspace_only_points.empty()) j["airspace"] = airspace_json(data);
  std::string html;
  const std::string payload = script_safe(j);
  html.reserve(page.size() + payload.size());
  html.append(page.substr(0, at));
  html.append(payload);
  html.append(page.substr(at + kDataMarker.size()));
  return html;
}

void write_view_html(const std::filesystem::path& path, const ViewData& data) {
  write_text_file(path, view_html(data));
}

}  // namespace fcplan::io
