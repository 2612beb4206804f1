// The contact law inside the engine, against closed forms, with unequal spheres where it matters:
// rolling moment slope k_s R^2 with R = R1 R2 / (R1 + R2), equal and opposite moments on the two
// spheres, angular momentum of a colliding pair conserved; the stiffness rule with min(R1, R2);
// springs that turn with the contact frame (the pair rolling over, or spinning about its normal);
// the wall's effective radius R1; and PFC local damping on a free sphere.
#include "engine_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double r1 = 1e-3, r2 = 0.6e-3;
/// Inertial masses this many times the real ones: the spheres keep the velocities and spins a
/// test gives them while the springs are measured.
constexpr double immovable = 1e15;

/// Sphere 0 of radius r1 at the origin, sphere 1 of radius r2 on +x, overlapping by `overlap`;
/// the normal from 1 to 0 is -x.
SimulationState unequal_pair(double overlap, double density_scale)
{
  SimulationState s;
  s.add_sphere(Vec3(0, 0, 0), r1, density, density_scale);
  s.add_sphere(Vec3(r1 + r2 - overlap, 0, 0), r2, density, density_scale);
  return s;
}

const ContactHistory& only_pair(const Simulation& sim)
{
  EXPECT_EQ(sim.state().contacts.pairs.touching_count(), 1u);
  const ContactTable& t = sim.state().contacts.pairs;
  for (std::size_t e = 0; e < t.size(); ++e)
    if (t.touching[e])
      return t.history[e];
  return t.history.at(0);
}

double reduced_radius() { return r1 * r2 / (r1 + r2); }
double pair_kn() { return std::numbers::pi * r2 * r2 * emod / (r1 + r2); } // r = min(R1, R2)
} // namespace

TEST(EngineContacts, UnequalSpheresPressTogetherWithTheSmallerRadiusStiffness)
{
  const double overlap = 1e-6;
  Simulation sim(unequal_pair(overlap, immovable), law(0.3, 0.0), law(0.0, 0.0), settings(1e-9));
  sim.step();
  EXPECT_NEAR(-sim.bodies().force[0].x(), pair_kn() * overlap, 1e-9 * pair_kn() * overlap);
  EXPECT_NEAR(sim.bodies().force[1].x(), pair_kn() * overlap, 1e-9 * pair_kn() * overlap);
}

TEST(EngineContacts, RollingMomentGrowsAtKsRbarSquaredOppositeOnTheTwoSpheres)
{
  // Spins that roll the spheres over each other without slip at the contact: a relative bend
  // rotation, no tangential motion. Sphere 0's arm is +(r1 - overlap/2) x, sphere 1's -(r2 - ...).
  const double overlap = 2e-6, dt = 1e-9, w0 = 20.0;
  const double a0 = r1 - 0.5 * overlap, a1 = r2 - 0.5 * overlap;
  SimulationState s = unequal_pair(overlap, immovable);
  s.bodies.spin[0] = Vec3(0, w0, 0);
  s.bodies.spin[1] = Vec3(0, -w0 * a0 / a1, 0); // contact points move together
  Simulation sim(std::move(s), law(0.3, 10.0), law(0.0, 0.0), settings(dt));
  const int steps = 50;
  sim.run(steps);
  const double ks = pair_kn(); // k_n / k_s = 1
  const double rbar = reduced_radius();
  const double relative_spin = w0 * (1.0 + a0 / a1);
  const Vec3 expected = -ks * rbar * rbar * relative_spin * steps * dt * Vec3::UnitY();
  const ContactHistory& h = only_pair(sim);
  EXPECT_NEAR((h.rolling_moment - expected).norm(), 0.0, 1e-6 * expected.norm());
  EXPECT_LT(h.shear_force.norm(), 1e-9 * pair_kn() * overlap); // no slip, no shear spring
  // The moment of the last step acts on sphere 0 and its reaction on sphere 1 (the normal force
  // has no moment about either centre).
  const Vec3 last = -ks * rbar * rbar * relative_spin * steps * dt * Vec3::UnitY();
  EXPECT_NEAR((sim.bodies().torque[0] - last).norm(), 0.0, 1e-6 * last.norm());
  EXPECT_NEAR((sim.bodies().torque[1] + last).norm(), 0.0, 1e-6 * last.norm());
}

TEST(EngineContacts, ACollidingPairOfSpinningUnequalSpheresConservesAngularMomentum)
{
  // An oblique collision with spins, sliding and rolling resistance at work, no damping: the
  // total angular momentum about the origin (spins and orbits) is unchanged.
  SimulationState s;
  s.add_sphere(Vec3(0, 0, 0), r1, density, 1.0);
  s.add_sphere(Vec3(r1 + r2 + 1e-6, 0.4 * r2, 0.1 * r2), r2, density, 1.0);
  s.bodies.velocity[0] = Vec3(0.05, 0.01, 0.0);
  s.bodies.velocity[1] = Vec3(-0.05, 0.0, 0.01);
  s.bodies.spin[0] = Vec3(30, -80, 50);
  s.bodies.spin[1] = Vec3(-60, 120, 10);
  Simulation sim(std::move(s), law(0.3, 0.5), law(0.0, 0.0), settings(2e-9));
  auto angular_momentum = [&]
  {
    const Bodies& b = sim.bodies();
    Vec3 l = Vec3::Zero();
    for (std::size_t i = 0; i < b.size(); ++i)
      l += b.inertia[i].cwiseProduct(b.spin[i]) + b.mass[i] * b.position[i].cross(b.velocity[i]);
    return l;
  };
  const Vec3 before = angular_momentum();
  double largest_moment = 0.0;
  bool touched = false;
  for (int n = 0; n < 200000; ++n)
  {
    sim.step();
    const bool touching = sim.state().contacts.pairs.touching_count() > 0;
    if (touching)
      largest_moment = std::max(largest_moment, only_pair(sim).rolling_moment.norm());
    touched = touched || touching;
    if (touched && !touching)
      break;
  }
  ASSERT_TRUE(touched);
  // The rolling moment carried a good share of the angular momentum: a wrong reaction would
  // show far above the tolerance.
  const double scale = before.norm();
  EXPECT_GT(largest_moment * 1e-6 /* ~ contact time */, 1e-4 * scale);
  EXPECT_NEAR((angular_momentum() - before).norm(), 0.0, 1e-9 * scale);
}

TEST(EngineContacts, ASpringTurnsWithAPairThatSpinsRigidlyAboutItsNormal)
{
  const double overlap = 2e-6, dt = 1e-9, spin = 500.0;
  SimulationState s = unequal_pair(overlap, immovable);
  s.bodies.velocity[1] = Vec3(0, 1e-3, 0); // load the shear spring along y
  Simulation sim(std::move(s), law(0.5, 0.5), law(0.0, 0.0), settings(dt));
  sim.run(100);
  sim.bodies().velocity[1].setZero();
  sim.step();
  const Vec3 loaded = only_pair(sim).shear_force;
  ASSERT_GT(loaded.norm(), 0.0);
  ASSERT_NEAR(loaded.normalized().dot(Vec3::UnitY()), 1.0, 1e-9);
  // Both spin about the line of centres (the normal) and sphere 1 moves with the rotation of the
  // pair about sphere 0 (the loading moved it off the x axis by 1e-10 m): a rigid rotation.
  Bodies& b = sim.bodies();
  b.spin[0] = b.spin[1] = Vec3(spin, 0, 0);
  b.velocity[1] = b.spin[0].cross(b.position[1] - b.position[0]);
  const int steps = 2000;
  sim.run(steps);
  const Vec3 turned = only_pair(sim).shear_force;
  const double angle = spin * steps * dt;
  const Vec3 expected = loaded.norm() * (std::cos(angle) * Vec3::UnitY() + std::sin(angle) * Vec3::UnitZ());
  EXPECT_NEAR(turned.norm(), loaded.norm(), 1e-6 * loaded.norm());
  EXPECT_NEAR((turned - expected).norm(), 0.0, 1e-6 * loaded.norm());
}

TEST(EngineContacts, AtAWallTheSpringTurnsAtHalfTheSpheresSpinAboutTheNormal)
{
  // The wall does not spin: the contact frame turns at the mean of the two spins (PFC), half the
  // sphere's own.
  const double overlap = 1e-6, dt = 1e-9, spin = 400.0;
  SimulationState s;
  s.add_sphere(Vec3(0, 0, r1 - overlap), r1, density, immovable);
  s.bodies.velocity[0] = Vec3(1e-3, 0, 0); // load the wall's shear spring along x
  s.walls = {floor_wall()};
  Simulation sim(std::move(s), law(0.3, 0.0), law(0.8, 0.0), settings(dt));
  sim.run(100);
  sim.bodies().velocity[0].setZero();
  sim.bodies().spin[0] = Vec3(0, 0, spin); // about the floor's normal
  const ContactTable& walls = sim.state().contacts.walls;
  auto spring = [&]
  {
    for (std::size_t e = 0; e < walls.size(); ++e)
      if (walls.touching[e])
        return walls.history[e].shear_force;
    return Vec3(Vec3::Zero());
  };
  sim.step();
  const Vec3 loaded = spring();
  const int steps = 2000;
  sim.run(steps);
  const double angle = std::atan2(spring().y(), spring().x()) - std::atan2(loaded.y(), loaded.x());
  EXPECT_NEAR(angle, 0.5 * spin * steps * dt, 1e-6);
  EXPECT_NEAR(spring().norm(), loaded.norm(), 1e-9 * loaded.norm());
}

TEST(EngineContacts, TheRollingMomentTurnsWithThePairRollingOver)
{
  // The pair rotates rigidly about z: the normal turns a quarter turn in the xy plane; a rolling
  // moment stored along the in-plane tangent must turn with it and keep its size.
  const double overlap = 2e-6, dt = 1e-9, rate = 2000.0;
  SimulationState s = unequal_pair(overlap, immovable);
  const Vec3 x0 = s.bodies.position[0], x1 = s.bodies.position[1];
  s.bodies.spin[0] = Vec3(0, 50, 0); // roll about y to store a moment along y
  Simulation sim(std::move(s), law(0.5, 5.0), law(0.0, 0.0), settings(dt));
  sim.run(20);
  sim.bodies().spin[0].setZero();
  sim.step();
  const Vec3 stored = only_pair(sim).rolling_moment;
  ASSERT_NEAR(stored.normalized().dot(Vec3::UnitY()), -1.0, 1e-9);
  const int steps = int(0.5 * std::numbers::pi / (rate * dt));
  for (int n = 1; n <= steps; ++n)
  {
    // Imposed motion: positions on the circle, velocities and spins of the rigid rotation.
    const Eigen::AngleAxisd turn(rate * dt * n, Vec3::UnitZ());
    Bodies& b = sim.bodies();
    b.position[0] = turn * x0;
    b.position[1] = turn * x1;
    for (int i = 0; i < 2; ++i)
    {
      b.velocity[i] = Vec3(0, 0, rate).cross(b.position[i]);
      b.spin[i] = Vec3(0, 0, rate);
    }
    sim.step();
  }
  const Vec3 normal = (sim.bodies().position[0] - sim.bodies().position[1]).normalized();
  const Vec3 moment = only_pair(sim).rolling_moment;
  const Vec3 expected = stored.norm() * Vec3::UnitZ().cross(normal); // -y turned with the pair
  EXPECT_NEAR(moment.norm(), stored.norm(), 1e-5 * stored.norm());
  EXPECT_NEAR(moment.dot(normal), 0.0, 1e-5 * stored.norm());
  EXPECT_NEAR((moment - expected).norm(), 0.0, 1e-3 * stored.norm());
}

TEST(EngineContacts, AWallCapsTheRollingMomentAtMuRTimesTheSphereRadiusTimesFn)
{
  const double overlap = 1e-6, mu_r = 0.3;
  SimulationState s;
  s.add_sphere(Vec3(0, 0, r1 - overlap), r1, density, immovable);
  s.bodies.spin[0] = Vec3(0, 100, 0);
  s.bodies.velocity[0] = Vec3(100 * r1, 0, 0); // rolling without slip on the floor
  s.walls = {floor_wall()};
  Simulation sim(std::move(s), law(0.3, 0.0), law(0.8, mu_r), settings(1e-9));
  sim.run(6000); // k_r = k_s R^2 reaches the cap after about 3 000 steps
  const ContactTable& walls = sim.state().contacts.walls;
  ASSERT_EQ(walls.touching_count(), 1u);
  const double fn = ContactStiffness{emod, 1.0}.normal_particle_wall(r1) * overlap;
  for (std::size_t e = 0; e < walls.size(); ++e)
  {
    if (walls.touching[e])
    {
      EXPECT_NEAR(walls.history[e].rolling_moment.norm(), mu_r * r1 * fn, 1e-6 * mu_r * r1 * fn);
    }
  }
}

TEST(EngineContacts, LocalDampingMakesAFreeSphereAccelerateAtOneMinusAlphaGWhileSpeedingUp)
{
  const double g = 9.81, alpha = 0.5, dt = 1e-5;
  SimulationState s;
  s.add_sphere(Vec3::Zero(), r1, density, 1.0);
  SimulationSettings set = settings(dt, g);
  set.local_damping = alpha;
  Simulation falling(s, law(0.3, 0.0), law(0.0, 0.0), set);
  // At rest sign(v) = 0, so the first step is undamped: v = -g dt, then -(1 - alpha) g per step.
  falling.run(1000);
  EXPECT_NEAR(falling.bodies().velocity[0].z(), -g * dt - (1 - alpha) * g * 999 * dt, 1e-14);
  // Thrown upwards, it slows down at (1 + alpha) g.
  s.bodies.velocity[0] = Vec3(0, 0, 1.0);
  Simulation rising(s, law(0.3, 0.0), law(0.0, 0.0), set);
  rising.run(1000);
  EXPECT_NEAR(rising.bodies().velocity[0].z(), 1.0 - (1 + alpha) * g * 1000 * dt, 1e-12);
}

TEST(EngineContacts, RemovingABodyKeepsTheOtherContactsForcesForTheNextMeasurement)
{
  // A pair pressed together on a floor and a lone sphere far off. Removing the lone one (escaped
  // grains are removed this way) or reordering the pair rebuilds the lists; a curve point or a
  // snapshot taken before the next step must still see the pair's and the floor's forces.
  auto pressed = []
  {
    SimulationState s;
    s.add_sphere(Vec3(0, 0, r1 - 1e-6), r1, density, 1.0);
    s.add_sphere(Vec3(0, 0, 3 * r1 - 3e-6), r1, density, 1.0);
    s.add_sphere(Vec3(0.02, 0, r1 + 5e-3), r1, density, 1.0);
    s.walls.push_back(floor_wall());
    Simulation sim(std::move(s), law(0.5, 0.2), law(0.5, 0.0), settings(1e-7, 9.81));
    sim.run(20);
    return sim;
  };
  for (const std::vector<std::uint32_t>& order : {std::vector<std::uint32_t>{0, 1}, {1, 0}})
  {
    Simulation sim = pressed();
    const ContactStatistics before = sim.contact_statistics();
    const double elastic = sim.energy().elastic;
    ASSERT_EQ(before.particle_contacts, 1);
    ASSERT_EQ(before.wall_contacts, 1);
    ASSERT_GT(elastic, 0.0);
    Snapshot a;
    sim.fill_snapshot(a, {});
    sim.reorder(order);
    const ContactStatistics after = sim.contact_statistics();
    EXPECT_EQ(after.particle_contacts, 1);
    EXPECT_EQ(after.wall_contacts, 1);
    EXPECT_EQ(after.bridges_across_gap, 0);
    EXPECT_DOUBLE_EQ(after.mean_contact_force, before.mean_contact_force);
    EXPECT_DOUBLE_EQ(sim.energy().elastic, elastic);
    Snapshot b;
    sim.fill_snapshot(b, {});
    ASSERT_EQ(b.normal_force.size(), 1u);
    EXPECT_EQ(b.normal_force, a.normal_force);
    EXPECT_EQ(b.wall_normal_force, a.wall_normal_force);
  }
}
