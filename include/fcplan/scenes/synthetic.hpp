// Deterministic synthetic surface clouds with known answers, for tests and the demo.
// Every scene is built from tubes (a segment and a radius) and boxes, sampled on their surfaces at
// a fixed spacing; surface points that fall inside another part are dropped, so a union of tubes
// is a clean surface. The known answers ride along: the skeleton's segments, the branch count.
#pragma once

#include <string>
#include <vector>

#include "fcplan/core/types.hpp"

namespace fcplan::scenes {

struct Tube {
  Vec3 a, b;        // axis end points
  double radius_m;
  bool cap_a = true, cap_b = true;  // close the ends with discs
};

struct Box {
  Vec3 min, max;
  bool bottom = false;  // sample the bottom face too
};

struct SyntheticScene {
  std::string name;
  std::vector<Vec3> points;
  std::vector<Tube> tubes;             // the parts, for tests (a tube's axis is its skeleton)
  std::vector<Box> boxes;
  int expected_branches = 0;           // the paper's decomposition of this shape (0: none known)
  bool has_ground = false;
  double ground_z_m = 0.0;
  Vec3 start_m = Vec3::Zero();          // a start position outside the structure
};

struct SceneOptions {
  double spacing_m = 0.25;   // surface sampling spacing
  double radius_m = 1.5;     // tube radius
  double length_m = 16.0;    // arm length
};

// A vertical cylinder: one branch, skeleton = its axis (0,0,0)-(0,0,length).
SyntheticScene cylinder(const SceneOptions& o = {});
// A horizontal tube along x with a second tube joining its middle along +y: 3 branches, one joint.
SyntheticScene t_junction(const SceneOptions& o = {});
// Two horizontal tubes crossing at the origin: 4 branches, one joint.
SyntheticScene cross(const SceneOptions& o = {});
// A tube along +x and one along +y meeting at the origin at 90 degrees: 2 branches split at the bend.
SyntheticScene l_bend(const SceneOptions& o = {});
// A box building (length_m x length_m/2 x length_m) standing on a ground plane z = 0.
SyntheticScene box_building(const SceneOptions& o = {});
// A vertical tower with two horizontal arms near its top.
SyntheticScene tower(const SceneOptions& o = {});

// Users' structures, where some of the surface cannot be seen as a naive plan expects
// (expected_branches 0: no one decomposition is known for them):
// A bridge deck on two piers, with a closed box girder under it whose inner faces are in the cloud.
SyntheticScene box_girder(const SceneOptions& o = {});
// A roof 40 m by 25 m on twelve thin columns, open at the sides; its underside is 3.6 m above the ground.
SyntheticScene canopy(const SceneOptions& o = {});
// A square lattice tower: four legs and, in 2.5 m bays, horizontal and diagonal members (thin tubes).
SyntheticScene lattice_tower(const SceneOptions& o = {});

// The scene names above, and the scene by name ("cylinder", "t_junction", "cross", "l_bend",
// "box_building", "tower", "box_girder", "canopy", "lattice_tower"); throws fcplan::InputError for
// an unknown name, listing the valid ones.
std::vector<std::string> scene_names();
SyntheticScene make_scene(const std::string& name, const SceneOptions& o = {});

// Surface sampling of the parts (exposed for tests that build their own worlds).
std::vector<Vec3> sample_tubes(const std::vector<Tube>& tubes, double spacing_m);
void add_box_surface(const Box& box, double spacing_m, std::vector<Vec3>& out);
void add_ground(double z, const Vec3& centre, double half_size_m, double spacing_m, std::vector<Vec3>& out);

}  // namespace fcplan::scenes
