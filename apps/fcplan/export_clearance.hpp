// The plan's cloud and map for checking mission legs (mission::LegClearance): the cloud the plan
// was made for, in the plan files' frame, its kd-tree, and the planner's inflated map at the
// plan's resolution and drone radius, so that a leg passes the test the planner's legs passed.
#pragma once

#include <memory>
#include <string>

#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/io/mission/mission.hpp"
#include "fcplan/mission/leg_clearance.hpp"
#include "fcplan/planning/safe_space.hpp"
#include "fcplan/viewpoints/viewpoints.hpp"

namespace fcplan::app {

class Clearance {
 public:
  Clearance(std::vector<Vec3> points, const io::PlanFolder& plan);
  const mission::LegClearance& legs() const { return *legs_; }
  std::size_t points() const { return tree_.size(); }

 private:
  KdTree tree_;
  VoxelMap map_;
  std::unique_ptr<SafeSpace> safe_;
  std::unique_ptr<mission::LegClearance> legs_;
};

// The plan's cloud: `cloud_flag` when given, else report.json's input (a file, found as `fcplan
// view` finds it, or a built-in scene "synthetic:NAME" of `fcplan demo`). InputError saying to
// give --cloud when it cannot be found.
std::unique_ptr<Clearance> plan_clearance(const std::string& dir, const std::string& cloud_flag,
                                          const io::PlanFolder& plan);

}  // namespace fcplan::app
