// Binary collisions against their closed forms: contact duration pi sqrt(m*/k_n), restitution 1
// without damping and exp(-pi beta / sqrt(1 - beta^2)) with a normal dashpot; the same against a
// wall; and the first instants of a sphere hitting a wall edge.
#include "engine_fixture.hpp"

#include <gtest/gtest.h>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
struct Collision
{
  double duration = 0.0;    ///< s, time with overlap > 0
  double restitution = 0.0; ///< |v_n after| / |v_n before|
};

/// Two equal spheres approaching head-on at +-v along x.
Collision two_sphere_collision(double r, double v, double beta, double dt)
{
  SimulationState p;
  p.add_sphere(Vec3(-r - 1e-5, 0, 0), r, density, 1.0);
  p.add_sphere(Vec3(r + 1e-5, 0, 0), r, density, 1.0);
  p.bodies.velocity[0] = Vec3(v, 0, 0);
  p.bodies.velocity[1] = Vec3(-v, 0, 0);
  Simulation sim(std::move(p), law(0.3, 0.25, beta), law(0.0, 0.0), settings(dt));
  Collision c;
  bool touched = false;
  for (int n = 0; n < 1000000; ++n)
  {
    sim.step();
    const double gap = (sim.bodies().position[1] - sim.bodies().position[0]).norm() - 2 * r;
    if (gap < 0)
    {
      touched = true;
      c.duration += dt;
    }
    else if (touched)
      break;
  }
  c.restitution = (sim.bodies().velocity[1].x() - sim.bodies().velocity[0].x()) / (2 * v);
  return c;
}

Collision wall_collision(double r, double v, double dt)
{
  SimulationState p;
  p.add_sphere(Vec3(0, 0, r + 1e-5), r, density, 1.0);
  p.bodies.velocity[0] = Vec3(0, 0, -v);
  p.walls = {floor_wall()};
  Simulation sim(std::move(p), law(0.3, 0.25), law(0.0, 0.25), settings(dt));
  Collision c;
  bool touched = false;
  for (int n = 0; n < 1000000; ++n)
  {
    sim.step();
    if (sim.bodies().position[0].z() < r)
    {
      touched = true;
      c.duration += dt;
    }
    else if (touched)
      break;
  }
  c.restitution = sim.bodies().velocity[0].z() / v;
  return c;
}
} // namespace

TEST(Collision, ElasticSpheresBounceWithDurationPiSqrtMOverKAndRestitutionOne)
{
  const double r = 8e-4, v = 0.05;
  const double kn = ContactStiffness{emod, 1.0}.normal_particle_particle(r, r);
  const double m_eff = sphere_mass(r) / 2;
  const double expected = std::numbers::pi * std::sqrt(m_eff / kn);
  const Collision c = two_sphere_collision(r, v, 0.0, expected / 400);
  EXPECT_NEAR(c.duration / expected, 1.0, 0.01);
  EXPECT_NEAR(c.restitution, 1.0, 1e-3);
}

TEST(Collision, NormalDashpotGivesTheClosedFormRestitution)
{
  const double r = 8e-4, v = 0.05;
  for (double beta : {0.05, 0.2, 0.5})
  {
    const double kn = ContactStiffness{emod, 1.0}.normal_particle_particle(r, r);
    const double period = std::numbers::pi * std::sqrt(sphere_mass(r) / 2 / kn);
    const Collision c = two_sphere_collision(r, v, beta, period / 400);
    const double expected = std::exp(-std::numbers::pi * beta / std::sqrt(1 - beta * beta));
    EXPECT_NEAR(c.restitution, expected, 0.01 * expected) << "beta " << beta;
  }
}

TEST(Collision, SphereOnWallBouncesWithWallStiffness)
{
  const double r = 1e-3, v = 0.05;
  const double kn = ContactStiffness{emod, 1.0}.normal_particle_wall(r); // pi R E*
  const double expected = std::numbers::pi * std::sqrt(sphere_mass(r) / kn);
  const Collision c = wall_collision(r, v, expected / 400);
  EXPECT_NEAR(c.duration / expected, 1.0, 0.01);
  EXPECT_NEAR(c.restitution, 1.0, 1e-3);
}

TEST(Collision, WallEdgePushesAlongTheLineFromEdgeToCentre)
{
  // A sphere just beyond the edge x = 0.05 of the floor, centre below the floor's top surface
  // level + r: the contact is with the edge, so the force points from the edge to the centre.
  const double r = 1e-3;
  SimulationState p;
  const Vec3 centre(0.05 + 0.6 * r, 0, 0.6 * r);
  p.add_sphere(centre, r, density, 1.0);
  p.walls = {floor_wall()};
  Simulation sim(std::move(p), law(0.3, 0.0), law(0.0, 0.0), settings(1e-8));
  sim.step();
  const Vec3 f = sim.bodies().force[0];
  const Vec3 expected_direction = (centre - Vec3(0.05, 0, 0)).normalized();
  EXPECT_GT(f.norm(), 0.0);
  EXPECT_NEAR(f.normalized().dot(expected_direction), 1.0, 1e-9);
  EXPECT_NEAR(sim.walls()[0].force.norm(), f.norm(), 1e-12); // reaction on the wall
}
