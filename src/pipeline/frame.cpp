#include "fcplan/pipeline/frame.hpp"

namespace fcplan {

// Onto the local lattice, as the cloud readers put the points: the same config in two frames
// gives the same local values.
PlannerConfig LocalFrame::to_local(PlannerConfig c) const {
  if (c.scene.start_m) *c.scene.start_m = on_local_lattice(*c.scene.start_m - offset_m);
  if (c.scene.ground_z_m) *c.scene.ground_z_m = on_local_lattice(*c.scene.ground_z_m - offset_m.z());
  c.airspace.translate(-offset_m, true);
  if (c.mission.home_m) *c.mission.home_m = on_local_lattice(*c.mission.home_m - offset_m);
  for (auto& h : c.mission.homes_m)
    for (int i = 0; i < 3; ++i) h[i] = on_local_lattice(h[i] - offset_m[i]);
  return c;
}

PlannerConfig LocalFrame::to_input(PlannerConfig c) const {
  if (c.scene.start_m) *c.scene.start_m += offset_m;
  if (c.scene.ground_z_m) *c.scene.ground_z_m += offset_m.z();
  c.airspace.translate(offset_m);
  if (c.mission.home_m) *c.mission.home_m += offset_m;
  for (auto& h : c.mission.homes_m)
    for (int i = 0; i < 3; ++i) h[i] += offset_m[i];
  return c;
}

}  // namespace fcplan
