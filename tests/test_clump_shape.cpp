// Mass properties of clumps against closed forms: a sphere; two equal overlapping spheres on a
// tilted axis (volume from the lens formula, the two moments from the exact solid of revolution
// integrated in one dimension); three touching spheres (the parallel-axis theorem); and the
// refusals (no members, a member apart from the rest).
#include "model/clump_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace shearbox;

namespace
{
constexpr double pi = std::numbers::pi;

/// Moments of the union of two spheres of radius R with centres d apart, as a solid of
/// revolution: radius^2 at s along the axis is R^2 - (|s| - d/2)^2. Simpson's rule, 200 000 panels.
struct TwoSphereMoments
{
  double volume, axial, transverse;
};
TwoSphereMoments two_sphere_moments(double r, double d)
{
  const double end = 0.5 * d + r;
  const int n = 200000;
  const double h = 2.0 * end / n;
  TwoSphereMoments m{0, 0, 0};
  for (int k = 0; k <= n; ++k)
  {
    const double s = -end + k * h;
    const double t = std::abs(s) - 0.5 * d;
    const double r2 = std::max(0.0, r * r - t * t);
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    m.volume += w * pi * r2;
    m.axial += w * 0.5 * pi * r2 * r2;
    m.transverse += w * (0.25 * pi * r2 * r2 + pi * r2 * s * s);
  }
  m.volume *= h / 3;
  m.axial *= h / 3;
  m.transverse *= h / 3;
  return m;
}
} // namespace

TEST(ClumpShape, ASingleSphereHasTheMomentsOfASphere)
{
  const double r = 1e-3;
  const ClumpMassProperties p = clump_mass_properties({Vec3(0.1, -0.2, 0.3)}, {r});
  EXPECT_NEAR(p.volume / (4.0 / 3.0 * pi * r * r * r), 1.0, 2e-4);
  EXPECT_NEAR((p.centre - Vec3(0.1, -0.2, 0.3)).norm(), 0.0, 1e-6 * r);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(p.principal_moments[a] / (8.0 / 15.0 * pi * std::pow(r, 5)), 1.0, 1e-3);
  EXPECT_NEAR(p.member_offsets[0].norm(), 0.0, 1e-6 * r);
}

TEST(ClumpShape, TwoOverlappingSpheresOnATiltedAxis)
{
  const double r = 1e-3, d = 1e-3; // aspect ratio (d + 2R) / 2R = 1.5
  const Vec3 axis = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 middle(0.02, 0.01, 0.005);
  const ClumpMassProperties p =
    clump_mass_properties({middle - 0.5 * d * axis, middle + 0.5 * d * axis}, {r, r});
  const double lens = pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  const double volume = 2.0 * 4.0 / 3.0 * pi * r * r * r - lens;
  const TwoSphereMoments exact = two_sphere_moments(r, d);
  ASSERT_NEAR(exact.volume / volume, 1.0, 1e-9); // the quadrature itself is right
  EXPECT_NEAR(p.volume / volume, 1.0, 5e-4);
  EXPECT_NEAR((p.centre - middle).norm(), 0.0, 1e-4 * r); // the grid is not centred on it
  // A prolate body: the smallest moment is about the axis, the other two equal.
  EXPECT_NEAR(p.principal_moments[0] / exact.axial, 1.0, 1e-3);
  EXPECT_NEAR(p.principal_moments[1] / exact.transverse, 1.0, 1e-3);
  EXPECT_NEAR(p.principal_moments[2] / exact.transverse, 1.0, 1e-3);
  const Vec3 body_x = p.principal_frame * Vec3::UnitX();
  EXPECT_GT(std::abs(body_x.dot(axis)), 1.0 - 1e-6);
  // The members sit at +-d/2 on the body's x axis.
  for (const Vec3& offset : p.member_offsets)
  {
    EXPECT_NEAR(std::abs(offset.x()), 0.5 * d, 1e-4 * r);
    EXPECT_NEAR(offset.tail<2>().norm(), 0.0, 1e-4 * r);
  }
  // The frame maps the offsets back onto the given centres.
  EXPECT_NEAR((p.centre + p.principal_frame * p.member_offsets[1] - (middle + 0.5 * d * axis)).norm(),
              0.0, 1e-12);
}

TEST(ClumpShape, ThreeTouchingSpheresFollowTheParallelAxisTheorem)
{
  const double r = 2e-3;
  const ClumpMassProperties p =
    clump_mass_properties({Vec3(-2 * r, 0, 0), Vec3(0, 0, 0), Vec3(2 * r, 0, 0)}, {r, r, r});
  const double sphere = 4.0 / 3.0 * pi * r * r * r;
  const double own = 8.0 / 15.0 * pi * std::pow(r, 5);
  EXPECT_NEAR(p.volume / (3 * sphere), 1.0, 5e-4);
  EXPECT_NEAR(p.principal_moments[0] / (3 * own), 1.0, 1e-3);
  EXPECT_NEAR(p.principal_moments[1] / (3 * own + 2 * sphere * 4 * r * r), 1.0, 1e-3);
}

TEST(ClumpShape, RefusesNoMembersBadRadiiAndMembersApart)
{
  EXPECT_THROW(clump_mass_properties({}, {}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({Vec3::Zero()}, {0.0}), std::invalid_argument);
  EXPECT_THROW(clump_mass_properties({Vec3::Zero(), Vec3(3e-3, 0, 0)}, {1e-3, 1e-3}),
               std::invalid_argument);
  EXPECT_NO_THROW(clump_mass_properties({Vec3::Zero(), Vec3(2e-3, 0, 0)}, {1e-3, 1e-3}, 20));
}
