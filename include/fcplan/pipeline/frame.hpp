// The two frames of a plan. The input frame is the cloud file's (or the caller's array's): the
// user's config (scene.start_m, scene.ground_z_m) and every file written are in it. The local frame
// is the input frame less the cloud's offset (io's readers recentre a georeferenced cloud so that
// the stages keep centimetres in float precision); the stages work in it.
#pragma once

#include "fcplan/core/config.hpp"
#include "fcplan/core/types.hpp"

namespace fcplan {

struct LocalFrame {
  Vec3 offset_m = Vec3::Zero();  // input = local + offset_m

  Vec3 to_input(const Vec3& local) const { return local + offset_m; }
  Vec3 to_local(const Vec3& input) const { return input - offset_m; }
  Pose to_input(Pose local) const {
    local.position += offset_m;
    return local;
  }
  Pose to_local(Pose input) const {
    input.position -= offset_m;
    return input;
  }
  // The config's positions (scene.start_m, scene.ground_z_m, the airspace) moved between the frames.
  PlannerConfig to_local(PlannerConfig input) const;
  PlannerConfig to_input(PlannerConfig local) const;
};

}  // namespace fcplan
