#include "fcplan/pipeline/frame.hpp"

namespace fcplan {

PlannerConfig LocalFrame::to_local(PlannerConfig c) const {
  if (c.scene.start_m) *c.scene.start_m -= offset_m;
  if (c.scene.ground_z_m) *c.scene.ground_z_m -= offset_m.z();
  c.airspace.translate(-offset_m);
  return c;
}

PlannerConfig LocalFrame::to_input(PlannerConfig c) const {
  if (c.scene.start_m) *c.scene.start_m += offset_m;
  if (c.scene.ground_z_m) *c.scene.ground_z_m += offset_m.z();
  c.airspace.translate(offset_m);
  return c;
}

}  // namespace fcplan
