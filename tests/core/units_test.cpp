// A cloud's size as a structure in metres: the structures a drone inspects pass, a file in
// centimetres or millimetres is named with the --scale that fixes it.
#include <gtest/gtest.h>

#include "fcplan/core/units.hpp"

namespace fcplan {
namespace {

Aabb box(double x, double y, double z) { return {Vec3(-x / 2, 100, 3), Vec3(x / 2, 100 + y, 3 + z)}; }

TEST(Units, StructuresInMetresPass) {
  EXPECT_FALSE(units_problem(box(73.8, 70.2, 41.0)));     // Pipe
  EXPECT_FALSE(units_problem(box(5000.0, 30.0, 120.0)));  // a 5 km bridge
  EXPECT_FALSE(units_problem(box(828.0, 900.0, 828.0)));  // the tallest building, on a large site
  EXPECT_FALSE(units_problem(box(0.8, 0.8, 1000.0)));     // a kilometre-tall mast
  EXPECT_FALSE(units_problem(box(19000.0, 40.0, 60.0)));  // a causeway
  EXPECT_FALSE(units_problem(box(0.3, 0.2, 0.1)));        // small, but not this check's business
}

TEST(Units, CentimetresAndMillimetresAreNamedWithTheirScale) {
  // A building 38 m tall and 20 m wide, in millimetres.
  const auto mm = units_problem(box(20000.0, 20000.0, 38000.0));
  ASSERT_TRUE(mm);
  for (const char* part : {"2e+04 x 2e+04 x 3.8e+04 m", "--scale 0.01 makes it 200 x 200 x 380 m",
                           "--scale 0.001 makes it 20 x 20 x 38 m", "crop it"})
    EXPECT_NE(mm->find(part), std::string::npos) << part << " in: " << *mm;
  // The same building in centimetres, lying on its side (a Y-up mesh): 3.8 km by 2 km.
  EXPECT_TRUE(units_problem(box(2000.0, 3800.0, 2000.0)));
  EXPECT_TRUE(units_problem(box(1200.0, 1100.0, 50.0)));  // an area, not a structure
  EXPECT_TRUE(units_problem(box(25000.0, 10.0, 10.0)));   // longer than any structure
  EXPECT_TRUE(units_problem(box(300.0, 300.0, 1600.0)));  // a 16 m tower in centimetres
}

}  // namespace
}  // namespace fcplan
