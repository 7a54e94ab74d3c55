// The context shared by the two ways of choosing viewpoints (private to src/viewpoints):
// the surface units, the metric's occlusion grid, the camera, visibility and safety models,
// the sampling rays, and the result being filled.
#pragma once

#include <chrono>
#include <string>

#include "fcplan/viewpoints/lazy_cover.hpp"
#include "fcplan/viewpoints/steps.hpp"
#include "fcplan/viewpoints/uncovered.hpp"

namespace fcplan::detail {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

class Generator {
 public:
  Generator(const std::vector<Vec3>& points, const Decomposition& decomposition, const ViewpointStageConfig& config,
            VoxelMap& map, const RayOwners& owners, SurfaceUnits units);

  // The paper's V-C: assignment, gravitation, re-sampling of what stays uncovered (paper_flow.cpp).
  void run_paper(ViewpointResult& out);
  // Lazy greedy set cover over eq. 3 and normal poses, then repair rounds (greedy_flow.cpp).
  void run_greedy(ViewpointResult& out);

 private:
  int subspace_of(std::uint32_t u) const {
    const int o = owners_.owner[units_.rep(u)];
    return o >= 0 ? owners_.subspace[o] : 0;
  }
  int seed_spacing() const;
  // Per unit a direction for seeding: its sampling ray, or away from the cloud's centre.
  std::vector<Vec3> seeding_directions(const std::vector<char>& include) const;
  // New viewpoints for seeds among the `uncovered` units (sample_for_unit, in parallel);
  // `closer[k]` tells whether pose k is a closer look (it sees only the units that face it).
  void sample_uncovered(const std::vector<char>& uncovered, int spacing, std::vector<Pose>& poses,
                        std::vector<int>& subspaces, std::vector<char>& closer);
  // The facing test of the closer looks (faces_eye) for unit u and an eye.
  bool faces(std::uint32_t u, const Vec3& eye) const { return faces_eye(outward_[u], points_[units_.rep(u)], eye); }
  // Fills the result from the chosen poses and the units each is credited with.
  void finish(const std::vector<Candidate>& chosen, const std::vector<UnitSet>& credited, ViewpointResult& out);

  // Paper flow.
  void evaluate_from(std::size_t first);
  void record(ViewpointResult& out, const std::string& name, const std::vector<int>& set, Clock::time_point t);
  void initial_viewpoints(std::vector<int>& fresh);
  std::vector<int> update_poses(const std::vector<int>& fresh, const std::vector<char>& open, ViewpointResult& out,
                                const char* assigned_name, const char* moved_name);

  // Greedy flow.
  // Poses for seed units among `include` at `spacing` voxels: along the sampling ray (eq. 3) and
  // along the surface normal, each kept when safe and seeing its seed.
  void candidate_pool(const std::vector<char>& include, int spacing, std::vector<Pose>& poses,
                      std::vector<int>& subspaces) const;

  const std::vector<Vec3>& points_;
  const ViewpointStageConfig& config_;
  const RayOwners& owners_;
  SurfaceUnits units_;
  SparseOccupancy occlusion_;
  Camera camera_;
  VisibilityModel visibility_;
  SafetyModel safety_;
  int subspace_count_;
  std::vector<Vec3> ray_direction_;   // per unit: its sampling ray (zero when it has none)
  std::vector<UnseenReason> reason_;  // per unit: why the last attempt to see it failed
  std::vector<Vec3> outward_;         // per unit: outward_normal, filled when a closer look is first found
  std::vector<Candidate> pool_;       // paper flow: every pose evaluated
  std::vector<char> facing_only_;     // paper flow, per pool entry: a closer look (or moved from one)
  int evaluated_ = 0;
};

}  // namespace fcplan::detail
