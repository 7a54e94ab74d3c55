#include "fcplan/pipeline/frame.hpp"

namespace fcplan {

PlannerConfig LocalFrame::to_local(PlannerConfig c) const {
  if (c.scene.start_m) *c.scene.start_m -= offset_m;
  if (c.scene.ground_z_m) *c.scene.ground_z_m -= offset_m.z();
  c.airspace.translate(-offset_m);
  if (c.mission.home_m) *c.mission.home_m -= offset_m;
  for (auto& h : c.mission.homes_m)
    for (int i = 0; i < 3; ++i) h[i] -= offset_m[i];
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
