// A sphere on the floor under gravity, against the closed forms of rigid-body mechanics:
// sliding decelerates at mu g until it rolls at 5/7 of its initial speed; rolling resistance
// decelerates a rolling sphere at mu_r g / (1 + 2/5).
#include "engine_fixture.hpp"

#include <gtest/gtest.h>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double r = 1e-3, g = 9.81, dt = 2e-7;

Simulation sphere_on_floor(double mu_wall, double mu_r_wall, const Vec3& v0, const Vec3& w0)
{
  const double kn = ContactStiffness{emod, 1.0}.normal_particle_wall(r);
  SimulationState p;
  p.add_sphere(Vec3(0, 0, r - sphere_mass(r) * g / kn), r, density, 1.0); // at rest on its spring
  p.bodies.velocity[0] = v0;
  p.bodies.spin[0] = w0;
  // A normal dashpot at the wall removes vertical ringing; it does not act tangentially.
  ContactLaw wall{NormalLinear{}, ViscousDamping{0.7, 0.0}, TangentialCoulomb{mu_wall},
                  ContactLaw::Rolling{NoRolling{}}};
  if (mu_r_wall > 0)
    wall.rolling = RollingLinear{mu_r_wall};
  p.walls = {floor_wall()};
  return Simulation(std::move(p), law(0.3, 0.0), wall, settings(dt, g));
}
} // namespace

TEST(WallContact, SlidingSphereDeceleratesAtMuGThenRollsAtFiveSevenths)
{
  const double mu = 0.3, v0 = 0.05;
  Simulation sim = sphere_on_floor(mu, 0.0, Vec3(v0, 0, 0), Vec3::Zero());
  const int slip_steps = int(2.0 * v0 / (7.0 * mu * g) / dt); // closed-form end of slip
  sim.run(slip_steps / 10); // let the vertical ringing die under the normal dashpot
  const double t0 = sim.time(), v_start = sim.bodies().velocity[0].x();
  sim.run(slip_steps / 2);
  const double decel = (v_start - sim.bodies().velocity[0].x()) / (sim.time() - t0);
  EXPECT_NEAR(decel / (mu * g), 1.0, 5e-4); // mu itself, to 0.05 %
  sim.run(2 * slip_steps);
  EXPECT_NEAR(sim.bodies().velocity[0].x(), 5.0 / 7.0 * v0, 0.001 * v0);
  EXPECT_NEAR(sim.bodies().spin[0].y() * r, 5.0 / 7.0 * v0, 0.001 * v0);
}

TEST(WallContact, RollingResistanceDeceleratesAtMuRGOverSevenFifths)
{
  const double mu_r = 0.1, v0 = 0.05;
  Simulation sim = sphere_on_floor(0.8, mu_r, Vec3(v0, 0, 0), Vec3(0, v0 / r, 0));
  sim.run(5000); // let the rolling moment reach its limit
  const double t0 = sim.time(), v_start = sim.bodies().velocity[0].x();
  sim.run(100000);
  const double decel = (v_start - sim.bodies().velocity[0].x()) / (sim.time() - t0);
  EXPECT_NEAR(decel, mu_r * g / 1.4, 0.02 * mu_r * g / 1.4);
  // Still rolling, not sliding: contact point at rest relative to the floor.
  EXPECT_NEAR(sim.bodies().velocity[0].x(), sim.bodies().spin[0].y() * r, 1e-4 * v0);
}

TEST(WallContact, RestingSphereCarriesItsWeightAndIsInEquilibrium)
{
  Simulation sim = sphere_on_floor(0.3, 0.25, Vec3::Zero(), Vec3::Zero());
  sim.run(20000);
  // The force the sphere exerts on the floor is its weight, downwards.
  EXPECT_NEAR(sim.walls()[0].force.z(), -sphere_mass(r) * g, 1e-6 * sphere_mass(r) * g);
  EXPECT_LT(sim.bodies().velocity[0].norm(), 1e-6);
}
