// view.html: one self-contained page that shows a plan in 3D in any browser, with no network and no
// server (issue 8). The page template (three.js and the viewer, viewer/src) is bundled at build time
// and compiled into fcplan::io; write_view_html fills it with a plan's data.
//
// In the page, large arrays are base64 of little-endian typed arrays (Float32Array, Int32Array,
// Uint32Array), not JSON number lists, so that a 75,000-point cloud stays a few MB.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"
#include "fcplan/planning/coverage_path.hpp"
#include "fcplan/skeleton/decomposition.hpp"

namespace fcplan::io {

struct ViewData {
  std::string title = "fcplan plan";  // the page's heading (scene or cloud name)
  std::string subtitle;               // a line under it (what the plan is of, when)

  // The surface cloud (local frame), and per point: its subspace (-1 = none) and the time of the
  // first trajectory pose that sees it (eval::first_seen_times; +infinity = never). Either list may
  // be empty when unknown; otherwise it has one entry per point.
  std::vector<Vec3> points;
  std::vector<int> point_subspace;
  std::vector<double> first_seen_s;

  // The skeleton graph; `vertex_branch` gives each vertex's branch (= subspace; -1 for joints or
  // none), empty when unknown.
  std::vector<Vec3> skeleton_vertices;
  std::vector<std::pair<int, int>> skeleton_edges;
  std::vector<int> skeleton_joints;
  std::vector<int> vertex_branch;

  struct Viewpoint {
    Pose pose;
    int subspace = 0;
    int seen_points = -1;  // cloud points this viewpoint sees (-1 = not recorded)
  };
  std::vector<Viewpoint> viewpoints;

  std::vector<Waypoint> path;  // the coverage path from the start position on

  struct Sample {
    double t_s = 0.0;
    Pose pose;
    double speed_mps = 0.0;
  };
  std::vector<Sample> trajectory;

  // A plan of several sorties (issue 22; `trajectory` then empty): each sortie's trajectory on the
  // mission's one timeline, its samples' times counted from the first take-off (its own times plus
  // start_s), so that drones in the air at once fly together. Empty for a single flight.
  struct Sortie {
    int id = 0;     // sorties.json's id (1-based): the folder sorties/NN
    int drone = 0;  // 1-based, as sorties.json gives it
    double start_s = 0.0;
    double duration_s = 0.0;
    std::vector<Sample> trajectory;
  };
  std::vector<Sortie> sorties;

  // The photo schedule (photos.csv, local frame), marked on the timeline, and per cloud point how
  // many of the photos see it (eval::photo_views: the coverage metric's frustum, range and
  // occlusion), for the cloud's "photos" colouring. Either may be empty when unknown.
  std::vector<TimedPose> photos;
  std::vector<std::uint16_t> photo_views;

  // Per cloud point, why no viewpoint sees it (pipeline/unseen_reasons.hpp: an UnseenCause, or
  // UnseenReasons::kSeen for a point seen or left out of the classification's sample), for the
  // cloud's "why unseen" colouring; empty when unknown.
  std::vector<std::uint8_t> unseen_reason;

  // Points reconstructed from the flight's photos (`fcplan view --recon`, local frame), each with
  // its distance to the nearest cloud point; both empty when there is no reconstruction.
  std::vector<Vec3> reconstruction;
  std::vector<double> reconstruction_error_m;

  // The airspace (core/airspace.hpp): the cloud points seen only from forbidden space (report.json's
  // airspace.seen_only_from_forbidden_point_indices, ascending), drawn in their own colour, and the
  // limits' outlines as line segments (local frame); both empty without an airspace.
  std::vector<std::uint32_t> airspace_only_points;
  std::vector<std::pair<Vec3, Vec3>> airspace_edges;

  // The camera: the frusta's field of view; the drone's frustum reaches max_range_m.
  double hfov_deg = 75.0, vfov_deg = 55.0, max_range_m = 11.0;

  // The report's key figures, shown in the side panel: the keys of report.json (`counts.*`,
  // `timings_ms.*`, `metrics.*`); any other keys are carried along unread.
  nlohmann::json report = nlohmann::json::object();

  void set_camera(const CameraConfig& camera);
  // The outlines of `airspace` (local frame; the ceiling counted from home_z): each box's edges, each
  // prism's rings at its floor and ceiling and its vertical edges, the fence from the cloud's lowest
  // point up to the ceiling (or the cloud's top), the ceiling as a rectangle over the cloud and the
  // fence; and the airspace-only points of `report` (report.json). Call after `points` is set.
  void set_airspace(const Airspace& airspace, double home_z, const nlohmann::json& report);
  // Vertices, edges and joints of `skeleton`, with each vertex's branch taken from the branches'
  // chains (the first branch through it; joints get -1).
  void set_skeleton(const Skeleton& skeleton);
};

// The page for `data`. Throws InputError naming the field when the lists disagree in size or an
// index is out of range, and when this build carries no template (FCPLAN_BUILD_VIEWER=OFF).
std::string view_html(const ViewData& data);

// Writes view_html(data) to `path` (via a temporary file and a rename).
void write_view_html(const std::filesystem::path& path, const ViewData& data);

}  // namespace fcplan::io
