#include "fcplan/io/trajectory_files.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"
#include "json_file.hpp"

namespace fcplan::io {
namespace {

using json = nlohmann::json;
constexpr const char* kDimNames[kTrajectoryDims] = {"x", "y", "z", "pitch", "yaw"};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

// A number that JSON can hold: infinity (no cloud, no clearance) becomes null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

void write_trajectory_pieces_json(const std::filesystem::path& path, const Trajectory& trajectory) {
  json pieces = json::array();
  for (const TrajectoryPiece& piece : trajectory.pieces()) {
    json p = {{"duration_s", piece.duration_s}};
    for (int d = 0; d < kTrajectoryDims; ++d) {
      json c = json::array();
      for (int k = 0; k < kPieceCoefficients; ++k) c.push_back(piece.coefficients(k, d));
      p[kDimNames[d]] = c;
    }
    pieces.push_back(p);
  }
  const json j = {{"schema_version", 1},
                  {"basis", "ascending powers of t, the time in seconds since the piece began"},
                  {"units", {{"x", "m"}, {"y", "m"}, {"z", "m"}, {"pitch", "rad"}, {"yaw", "rad (unwrapped)"}}},
                  {"duration_s", trajectory.duration_s()},
                  {"pitch_range_rad", {number(trajectory.pitch_min_rad()), number(trajectory.pitch_max_rad())}},
                  {"pitch_range_note", "sampled pitch saturates at these bounds (the gimbal's range); null: unbounded"},
                  {"pieces", pieces}};
  write_text_file(path, j.dump(1) + "\n");
}

Trajectory read_trajectory_pieces_json(const std::filesystem::path& path) {
  const json j = detail::read_json_file(path);
  if (!j.is_object() || !j.contains("pieces") || !j["pieces"].is_array())
    fail(path, "lacks the \"pieces\" array; write it with write_trajectory_pieces_json");
  std::vector<TrajectoryPiece> pieces;
  for (std::size_t i = 0; i < j["pieces"].size(); ++i) {
    const json& p = j["pieces"][i];
    const std::string where = "pieces[" + std::to_string(i) + "]";
    TrajectoryPiece piece;
    if (!p.is_object() || !p.contains("duration_s") || !p["duration_s"].is_number())
      fail(path, where + " lacks a numeric \"duration_s\"");
    piece.duration_s = p["duration_s"].get<double>();
    if (!(piece.duration_s >= 0.0) || !std::isfinite(piece.duration_s))
      fail(path, where + ".duration_s must be finite and >= 0");
    for (int d = 0; d < kTrajectoryDims; ++d) {
      const char* name = kDimNames[d];
      if (!p.contains(name) || !p[name].is_array() || p[name].size() != kPieceCoefficients)
        fail(path, where + "." + name + " must be an array of " + std::to_string(kPieceCoefficients) + " numbers");
      for (int k = 0; k < kPieceCoefficients; ++k) {
        const json& c = p[name][static_cast<std::size_t>(k)];
        if (!c.is_number() || !std::isfinite(c.get<double>()))
          fail(path, where + "." + name + "[" + std::to_string(k) + "] is not a finite number");
        piece.coefficients(k, d) = c.get<double>();
      }
    }
    pieces.push_back(piece);
  }
  Trajectory trajectory(std::move(pieces));
  if (j.contains("pitch_range_rad")) {
    const json& r = j["pitch_range_rad"];
    const auto bound = [&](std::size_t k, double unbounded) {
      if (r[k].is_null()) return unbounded;
      if (!r[k].is_number()) fail(path, "pitch_range_rad[" + std::to_string(k) + "] must be a number or null");
      return r[k].get<double>();
    };
    if (!r.is_array() || r.size() != 2) fail(path, "pitch_range_rad must be [min, max] in radians");
    const double inf = std::numeric_limits<double>::infinity();
    const double lo = bound(0, -inf), hi = bound(1, inf);
    if (!(lo <= hi)) fail(path, "pitch_range_rad's minimum exceeds its maximum");
    trajectory.set_pitch_range(lo, hi);
  }
  return trajectory;
}

std::vector<TrajectorySample> trajectory_csv_samples(const std::vector<TrajectoryState>& states) {
  std::vector<TrajectorySample> out;
  out.reserve(states.size());
  for (const TrajectoryState& s : states) out.push_back({s.t_s, Pose{s.position, s.pitch_rad, s.yaw_rad}, s.velocity});
  return out;
}

json trajectory_report(const TrajectoryResult& r, const PlannerConfig& config) {
  const TrajectoryChecks& c = r.checks;
  const LimitsConfig& l = config.limits;
  auto limit = [](double max, double limit_value, double t) {
    return json{{"max", max}, {"limit", limit_value}, {"ratio", max / limit_value}, {"at_t_s", t}};
  };
  return json{
      {"execution_time_s", r.execution_time_s},
      {"length_m", r.length_m},
      {"pieces", r.trajectory.pieces().size()},
      {"corridors", r.corridors.size()},
      {"checks",
       {{"dt_s", c.dt_s},
        {"speed_mps", limit(c.max_speed_mps, l.v_max_mps, c.max_speed_t_s)},
        {"acceleration_mps2", limit(c.max_acceleration_mps2, l.a_max_mps2, c.max_acceleration_t_s)},
        {"jerk_mps3", limit(c.max_jerk_mps3, l.j_max_mps3, c.max_jerk_t_s)},
        {"pitch_rate_radps", limit(c.max_pitch_rate_radps, l.pitch_rate_max_radps, c.max_pitch_rate_t_s)},
        {"yaw_rate_radps", limit(c.max_yaw_rate_radps, l.yaw_rate_max_radps, c.max_yaw_rate_t_s)},
        {"pitch_range_rad", {c.min_pitch_rad, c.max_pitch_rad}},
        {"pitch_saturated_s", c.pitch_saturated_s},
        {"min_clearance_m", number(c.min_clearance_m)},
        {"min_clearance_t_s", c.min_clearance_t_s},
        {"drone_radius_m", config.scene.drone_radius_m},
        {"max_corridor_excursion_m", c.max_corridor_excursion_m},
        {"min_height_above_ground_m", config.scene.ground() ? json(number(c.min_z_m - *config.scene.ground_z_m)) : json(nullptr)},
        {"ground_intrusion_m", config.scene.ground() ? json(number(c.ground_intrusion_m)) : json(nullptr)},
        {"min_airspace_margin_m", config.airspace.empty() ? json(nullptr) : json(number(c.min_airspace_margin_m))},
        {"min_airspace_margin_t_s", config.airspace.empty() ? json(nullptr) : json(c.min_airspace_margin_t_s)},
        {"airspace_nearest_limit", config.airspace.empty() ? json(nullptr) : json(c.airspace_limit)},
        {"tolerance", config.trajectory.advanced.limit_tolerance}}},
      {"violations", r.violations},
      {"notes", r.notes},
      {"time_stretched", r.time_stretched},
      {"optimiser",
       {{"iterations", r.iterations},
        {"evaluations", r.evaluations},
        {"restarts", r.restarts},
        {"status", r.optimiser_status},
        {"initial_cost", r.initial_cost},
        {"final_time_s", r.final_terms.time_s},
        {"final_penalty", r.final_terms.corridor + r.final_terms.dynamics}}},
      {"time_ms",
       {{"corridors", r.corridor_ms},
        {"optimise", r.optimise_ms},
        {"stretch", r.repair_ms},
        {"total", r.time_ms},
        {"checks", r.check_ms}}}};
}

}  // namespace fcplan::io
