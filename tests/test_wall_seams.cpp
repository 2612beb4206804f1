// Where the walls of the shear box meet, a grain feels one smooth boundary: pressed into a corner
// it feels exactly the faces it presses on; on the seam between the coplanar halves, or where a
// gap wall meets a side wall, exactly one face; on a real convex edge (the step the sheared lower
// box makes with its gap wall) exactly one edge contact; and the frictionless box pushes only
// along the normal, however the grain moves.
#include "engine_fixture.hpp"
#include "protocol/shear_box.hpp"

#include <gtest/gtest.h>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double r = 1e-3, overlap = 1e-6;
const ShearBoxGeometry geometry{0.03, 0.02, 0.024, 0.006, 0.01};
const double L = geometry.length, B = geometry.width, h = geometry.shear_plane();

/// One grain at `centre` (moving at `velocity`) in the frictionless box, its lower box moved by
/// `shear` in x; returns the simulation after one step.
Simulation grain_in_box(const Vec3& centre, double shear = 0.0, const Vec3& velocity = Vec3::Zero())
{
  SimulationState s;
  s.add_sphere(centre, r, density, 1.0);
  s.bodies.velocity[0] = velocity;
  ShearBox box = make_shear_box(geometry);
  for (Wall& w : box.walls)
    if (w.assembly == WallAssembly::LowerBox)
      w.origin.x() += shear;
  s.walls = box.walls;
  Simulation sim(std::move(s), law(0.3, 0.0), law(0.0, 0.0), settings(1e-9));
  sim.step();
  return sim;
}

double k() { return ContactStiffness{emod, 1.0}.normal_particle_wall(r); }

/// Force on the grain of the last step, over k * overlap: the sum of the unit normals of the faces
/// it presses on.
Vec3 force_in_face_units(const Simulation& sim) { return sim.bodies().force[0] / (k() * overlap); }
} // namespace

TEST(WallSeams, AGrainInALowerCornerFeelsItsThreeFaces)
{
  const Simulation sim = grain_in_box(Vec3(r - overlap, r - overlap, r - overlap));
  EXPECT_EQ(sim.contact_statistics().wall_contacts, 3);
  EXPECT_NEAR((force_in_face_units(sim) - Vec3(1, 1, 1)).norm(), 0.0, 1e-6);
}

TEST(WallSeams, OnTheSeamOfTheCoplanarHalvesAGrainFeelsOneFace)
{
  // Just below the seam (the upper half's bottom edge within reach), on it, and just above.
  for (double dz : {-0.03 * r, 0.0, 0.03 * r})
  {
    const Simulation sim = grain_in_box(Vec3(r - overlap, 0.5 * B, h + dz));
    EXPECT_EQ(sim.contact_statistics().wall_contacts, 1) << "dz " << dz;
    EXPECT_NEAR((force_in_face_units(sim) - Vec3(1, 0, 0)).norm(), 0.0, 1e-6) << "dz " << dz;
  }
  // The front side's halves meet the same way.
  const Simulation front = grain_in_box(Vec3(0.5 * L, r - overlap, h - 0.03 * r));
  EXPECT_EQ(front.contact_statistics().wall_contacts, 1);
  EXPECT_NEAR((force_in_face_units(front) - Vec3(0, 1, 0)).norm(), 0.0, 1e-6);
}

TEST(WallSeams, WhereTheGapWallMeetsTheSidesAGrainFeelsOneFace)
{
  // Before shearing: the lower box's top right edge at (L, h), shared with the right gap wall and
  // the upper box's right side.
  const Simulation before = grain_in_box(Vec3(L - r + overlap, 0.5 * B, h - 0.03 * r));
  EXPECT_EQ(before.contact_statistics().wall_contacts, 1);
  EXPECT_NEAR((force_in_face_units(before) - Vec3(-1, 0, 0)).norm(), 0.0, 1e-6);
  // Sheared 5 mm: a lower-box grain under the right gap wall, beside the upper side's edge.
  const double shear = 5e-3;
  const Simulation under = grain_in_box(Vec3(L + 0.02 * r, 0.5 * B, h - r + overlap), shear);
  EXPECT_EQ(under.contact_statistics().wall_contacts, 1);
  EXPECT_NEAR((force_in_face_units(under) - Vec3(0, 0, -1)).norm(), 0.0, 1e-6);
  // An upper-box grain resting on the left gap wall next to the lower box's left side.
  const Simulation on_gap = grain_in_box(Vec3(shear - 0.02 * r, 0.5 * B, h + r - overlap), shear);
  EXPECT_EQ(on_gap.contact_statistics().wall_contacts, 1);
  EXPECT_NEAR((force_in_face_units(on_gap) - Vec3(0, 0, 1)).norm(), 0.0, 1e-6);
}

TEST(WallSeams, ARealConvexEdgePushesOnceAlongTheLineFromTheEdge)
{
  // Sheared: the lower box's left side and the left gap wall make a step at (shear, h). A grain
  // above and right of it touches only the edge, at 45 degrees.
  const double shear = 5e-3;
  const Vec3 direction = Vec3(1, 0, 1).normalized();
  const Vec3 edge(shear, 0.5 * B, h);
  const Simulation sim = grain_in_box(edge + (r - overlap) * direction, shear);
  EXPECT_EQ(sim.contact_statistics().wall_contacts, 1);
  EXPECT_NEAR((force_in_face_units(sim) - direction).norm(), 0.0, 1e-6);
}

TEST(WallSeams, TheFrictionlessBoxPushesOnlyAlongTheNormalAtEverySeam)
{
  const Vec3 sliding(0.0, 0.02, 0.02); // along the seam and across it
  for (const Vec3& centre : {Vec3(r - overlap, 0.5 * B, h - 0.03 * r), Vec3(r - overlap, 0.5 * B, h),
                             Vec3(L - r + overlap, 0.5 * B, h - 0.03 * r)})
  {
    Simulation sim = grain_in_box(centre, 0.0, sliding);
    sim.run(20);
    const Vec3 f = sim.bodies().force[0];
    EXPECT_GT(std::abs(f.x()), 0.0);
    EXPECT_EQ(f.y(), 0.0) << centre.transpose();
    EXPECT_EQ(f.z(), 0.0) << centre.transpose();
    // The walls feel the same: the upper box gets no vertical force from a grain on its seam.
    for (const Wall& w : sim.walls())
      EXPECT_EQ(w.force.z(), 0.0) << w.name;
  }
}
