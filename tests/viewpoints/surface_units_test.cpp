// SurfaceUnits::normal against a brute-force oracle: the least principal axis of the points of
// the units within `reach` voxels, found voxel by voxel with find() and summed point by point
// about the centre voxel, must agree to rounding (the normal sums the units' moments). Sparse and
// dense patches, units at the grid's faces and across cell boundaries, far from the origin.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "fcplan/geometry/voxel_grid.hpp"
#include "fcplan/viewpoints/surface_units.hpp"

namespace fcplan {
namespace {

Vec3 oracle_normal(const SurfaceUnits& units, const std::vector<Vec3>& points, std::size_t u, int reach) {
  const Index3 centre = units.voxel(u);
  const Vec3 corner = units.origin() + centre.cast<double>() * units.resolution();  // the oracle sums about the centre
  for (int r = reach;; ++r) {
    Vec3 sum = Vec3::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int z = -r; z <= r; ++z)
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
          const long w = units.find(centre + Index3(x, y, z));
          if (w < 0) continue;
          for (auto p = units.points_begin(w); p != units.points_end(w); ++p) {
            const Vec3 q = points[*p] - corner;
            sum += q;
            outer += q * q.transpose();
            ++n;
          }
        }
    if (n >= 6 || r > reach) {
      if (n < 3) return Vec3::UnitZ();
      const Vec3 mean = sum / n;
      const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      return eig.eigenvectors().col(0).normalized();
    }
  }
}

TEST(SurfaceUnits, NormalsAreTheBruteForceOnes) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  std::vector<Vec3> points;
  // A wavy sheet, dense on one half and sparse on the other, and a few stray points.
  for (int k = 0; k < 6000; ++k) {
    const double x = 12.0 * d(rng), y = 9.0 * d(rng);
    if (x > 6.0 && d(rng) < 0.85) continue;
    points.emplace_back(x, y, 2.0 + std::sin(x) * 0.8 + 0.3 * y + 0.02 * d(rng));
  }
  for (int k = 0; k < 40; ++k) points.emplace_back(12.0 * d(rng), 9.0 * d(rng), 6.0 * d(rng));
  for (Vec3& p : points) p += Vec3(812.0, -433.0, 57.0);  // far from the origin, as survey frames are
  Aabb b{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
  for (const Vec3& p : points) b.min = b.min.cwiseMin(p), b.max = b.max.cwiseMax(p);
  const VoxelGrid lattice(Aabb{b.min, b.max}, 0.4, 0.0);  // units on the grid's faces too
  const SurfaceUnits units(points, lattice);
  ASSERT_GT(units.size(), 300u);
  int wider = 0;
  for (std::size_t u = 0; u < units.size(); ++u)
    for (int reach : {1, 2}) {
      const Vec3 got = units.normal(u, reach), want = oracle_normal(units, points, u, reach);
      // Unoriented: the same axis up to its sign.
      ASSERT_GT(std::abs(got.dot(want)), 1.0 - 1e-9) << "unit " << u << " reach " << reach;
      wider += reach == 1 && std::abs(got.dot(oracle_normal(units, points, u, 2))) < 1.0 - 1e-9;
    }
  EXPECT_GT(wider, 10);  // the reaches differ: both paths of the growing search are exercised
}

// Whether any point lies within r of a query, against the brute force over every point: queries
// near the sheet, on it, far from it and outside the lattice, radii from a voxel to metres, and
// query points at a cloud point's exact distance r (the test is inclusive).
TEST(SurfaceUnits, AnyPointWithinIsTheBruteForceAnswer) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  std::vector<Vec3> points;
  for (int k = 0; k < 4000; ++k) {
    const double x = 10.0 * d(rng), y = 8.0 * d(rng);
    points.emplace_back(x, y, 1.0 + std::cos(x) * 0.6 + 0.02 * d(rng));
  }
  Aabb b{Vec3::Constant(1e9), Vec3::Constant(-1e9)};
  for (const Vec3& p : points) b.min = b.min.cwiseMin(p), b.max = b.max.cwiseMax(p);
  const SurfaceUnits units(points, VoxelGrid(b, 0.4, 1.2));
  int yes = 0, no = 0;
  for (int q = 0; q < 3000; ++q) {
    const double r = 0.2 + 4.0 * d(rng);
    Vec3 p(-3.0 + 16.0 * d(rng), -3.0 + 14.0 * d(rng), -3.0 + 8.0 * d(rng));
    if (q % 5 == 0) {  // exactly r from a cloud point, along a random direction
      const Vec3 dir = Vec3(d(rng) - 0.5, d(rng) - 0.5, d(rng) - 0.5).normalized();
      p = points[rng() % points.size()] + r * dir;
    }
    bool expected = false;
    for (const Vec3& x : points) expected = expected || (x - p).squaredNorm() <= r * r;
    ASSERT_EQ(units.any_point_within(points, p, r), expected) << "query " << q;
    (expected ? yes : no) += 1;
  }
  EXPECT_GT(yes, 500);
  EXPECT_GT(no, 500);
}

}  // namespace
}  // namespace fcplan
