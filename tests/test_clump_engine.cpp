// Clumps (rigid bodies of several spheres, docs/effects.md `shape`) moved by the engine, against
// closed forms: a free clump keeps its momenta and energy and precesses at |L|/I1 like the
// torque-free symmetric top; its own members never form a contact; dropped on a floor it comes to
// rest lying flat at the height the wall springs give; two clumps colliding keep their total
// linear and angular momentum (the contact point is shared, so the engine's discrete sums keep
// them to round-off); two clumps touching through two member pairs are one contact of grains;
// and a packing of clumps is the same for any thread count.
#include "engine/simulation.hpp"
#include "engine_fixture.hpp"
#include "model/clump_shape.hpp"
#include "protocol/specimen_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double member_radius = 1e-3;

/// Two spheres of radius 1 mm whose centres are 1 mm apart (aspect ratio 1.5).
ClumpMassProperties dumbbell()
{
  return clump_mass_properties({Vec3(-0.5e-3, 0, 0), Vec3(0.5e-3, 0, 0)},
                               {member_radius, member_radius});
}

void add_dumbbell(SimulationState& state, const Vec3& centre, const Quat& orientation)
{
  const ClumpMassProperties c = dumbbell();
  state.add_clump(centre, orientation, c.member_offsets, {member_radius, member_radius}, c.volume,
                  c.principal_moments, density, 1.0);
}

/// Sum of m x × v + L over the bodies (real masses: the tests use no density scaling).
Vec3 total_angular_momentum(const Bodies& b)
{
  Vec3 j = Vec3::Zero();
  for (std::size_t i = 0; i < b.size(); ++i)
    j += b.mass[i] * b.position[i].cross(b.velocity[i]) + b.angular_momentum[i];
  return j;
}

Vec3 total_momentum(const Bodies& b)
{
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < b.size(); ++i)
    p += b.mass[i] * b.velocity[i];
  return p;
}

/// The state of one clump turning freely: L set from a spin about a tilted axis.
SimulationState spinning_dumbbell(const Vec3& body_spin)
{
  SimulationState state;
  add_dumbbell(state, Vec3::Zero(), Quat(Eigen::AngleAxisd(0.3, Vec3(0, 1, 1).normalized())));
  Bodies& b = state.bodies;
  // The grid integration leaves the two transverse moments equal to 2e-4 only: make them exactly
  // equal, so that the closed form of the symmetric top applies.
  const double transverse = 0.5 * (b.inertia[0].y() + b.inertia[0].z());
  b.inertia[0] = Vec3(b.inertia[0].x(), transverse, transverse);
  b.inv_inertial_moment[0] = b.inertia[0].cwiseInverse();
  b.velocity[0] = Vec3(0.01, 0, 0);
  b.angular_momentum[0] = b.orientation[0] * Vec3(b.inertia[0].cwiseProduct(body_spin));
  b.spin[0] = b.orientation[0] * body_spin;
  return state;
}
} // namespace

TEST(ClumpEngine, AFreeClumpKeepsItsMomentaAndEnergyAndPrecessesAtLOverI1)
{
  // The dumbbell is a symmetric top: axis x is its symmetry axis (smallest moment I3 here), the
  // two transverse moments are equal (I1). Its symmetry axis turns about L at |L| / I1.
  const double dt = 1e-6;
  Simulation sim(spinning_dumbbell(Vec3(30.0, 20.0, 0.0)), law(0.5, 0.0), law(0.0, 0.0),
                 settings(dt));
  ASSERT_TRUE(sim.has_clumps());
  const Bodies& b = sim.bodies();
  const double i3 = b.inertia[0].x(), i1 = b.inertia[0].y();
  ASSERT_LT(i3, i1);
  const Vec3 l = b.angular_momentum[0];
  const double e0 = sim.energy().kinetic;
  const Vec3 lz = l.normalized();
  const Vec3 axis0 = b.orientation[0] * Vec3::UnitX();
  const Vec3 lx = (axis0 - axis0.dot(lz) * lz).normalized();
  const Vec3 ly = lz.cross(lx);
  const double cone0 = std::acos(axis0.dot(lz));
  const double member_gap0 = (sim.sphere_positions()[1] - sim.sphere_positions()[0]).norm();
  double azimuth = 0.0, last = 0.0;
  const int steps = 100000; // 0.1 s: |L|/I1 ~ 26 rad/s turns the axis by 2.6 rad
  for (int k = 0; k < steps; ++k)
  {
    sim.step();
    const Vec3 a = b.orientation[0] * Vec3::UnitX();
    const double now = std::atan2(a.dot(ly), a.dot(lx));
    azimuth += std::remainder(now - last, 2 * std::numbers::pi);
    last = now;
  }
  EXPECT_EQ(sim.state().contacts.pairs.size(), 0u) << "members of one clump are never paired";
  EXPECT_LT((b.angular_momentum[0] - l).norm(), 1e-15 * l.norm()) << "no torque, no change";
  EXPECT_NEAR(sim.energy().kinetic, e0, 1e-6 * e0);
  EXPECT_NEAR(b.position[0].x(), 0.01 * dt * steps, 1e-12);
  // Rigid: the members stay as far apart as they were, and their centre is the body's.
  const auto& x = sim.sphere_positions();
  EXPECT_NEAR((x[1] - x[0]).norm(), member_gap0, 1e-12);
  EXPECT_LT((0.5 * (x[0] + x[1]) - b.position[0]).norm(), 1e-12);
  const Vec3 axis = b.orientation[0] * Vec3::UnitX();
  EXPECT_NEAR(std::acos(axis.dot(lz)), cone0, 1e-6);
  const double expected = l.norm() / i1 * dt * steps;
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(azimuth, expected, 1e-4 * expected);
  // The members' velocities are the rigid body's: v + w x r.
  const Vec3 r1 = x[1] - b.position[0];
  Snapshot snap;
  sim.fill_snapshot(snap, {});
  EXPECT_LT((snap.velocity[1] - (b.velocity[0] + b.spin[0].cross(r1))).norm(), 1e-12);
  // The blow-up check reads the fastest member, spin included, not the body's centre.
  EXPECT_DOUBLE_EQ(sim.max_speed(), std::max(snap.velocity[0].norm(), snap.velocity[1].norm()));
  EXPECT_GT(sim.max_speed(), b.velocity[0].norm() * 1.2);
}

TEST(ClumpEngine, DroppedOnAFloorItComesToRestLyingFlatOnBothMembers)
{
  SimulationState state;
  // Long axis tilted 30 degrees from the floor, the lower member 0.2 mm above it.
  const Quat tilt(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitY()));
  add_dumbbell(state, Vec3(0, 0, member_radius + 0.2e-3 + 0.5e-3 * std::sin(std::numbers::pi / 6)), tilt);
  state.walls.push_back(floor_wall());
  SimulationSettings s = settings(5e-7, 9.81);
  s.local_damping = 0.3;
  Simulation sim(std::move(state), law(0.5, 0.0), law(0.5, 0.0), s);
  sim.run(400000); // 0.2 s
  const Bodies& b = sim.bodies();
  const auto& x = sim.sphere_positions();
  // Each member carries half the weight on its wall spring: overlap m g / (2 k_n).
  const double kn = s.stiffness.normal_particle_wall(member_radius);
  const double overlap = b.mass[0] * 9.81 / (2.0 * kn);
  EXPECT_NEAR(x[0].z(), member_radius - overlap, 0.01 * overlap);
  EXPECT_NEAR(x[1].z(), member_radius - overlap, 0.01 * overlap);
  EXPECT_LT(b.velocity[0].norm(), 1e-5);
  EXPECT_EQ(sim.contact_statistics().wall_contacts, 2);
  EXPECT_NEAR(sim.walls()[0].force.z(), -b.mass[0] * 9.81, 1e-3 * b.mass[0] * 9.81)
    << "the floor carries the weight";
}

TEST(ClumpEngine, TwoClumpsCollidingKeepTheirTotalLinearAndAngularMomentum)
{
  // A glancing, frictional, rolling-resistant collision of two clumps turned differently: forces
  // and torques that spin them up and change their momenta, but not the totals.
  SimulationState state;
  add_dumbbell(state, Vec3(-2.2e-3, 0.4e-3, 0.1e-3), Quat(Eigen::AngleAxisd(0.7, Vec3(0, 0, 1))));
  add_dumbbell(state, Vec3(2.2e-3, -0.3e-3, -0.2e-3), Quat(Eigen::AngleAxisd(-0.4, Vec3(1, 1, 0).normalized())));
  state.bodies.velocity[0] = Vec3(0.5, 0, 0);
  state.bodies.velocity[1] = Vec3(-0.4, 0.05, 0);
  Simulation sim(std::move(state), law(0.5, 0.3), law(0.0, 0.0), settings(1e-7));
  const Vec3 p0 = total_momentum(sim.bodies());
  const Vec3 j0 = total_angular_momentum(sim.bodies());
  int touching_steps = 0;
  for (int k = 0; k < 150000; ++k)
  {
    sim.step();
    touching_steps += sim.contact_statistics().particle_contacts > 0;
  }
  // One impact lasts about pi sqrt(m*/k_n) ~ 6 us = 60 steps.
  ASSERT_GT(touching_steps, 20) << "they must have collided";
  const Bodies& b = sim.bodies();
  EXPECT_GT(b.spin[0].norm(), 1.0) << "a glancing blow spins the clumps";
  EXPECT_LT((total_momentum(b) - p0).norm(), 1e-12 * p0.norm() + 1e-18);
  const double scale = b.mass[0] * 2.2e-3 * 0.5; // |m x × v| of one clump
  EXPECT_LT((total_angular_momentum(b) - j0).norm(), 1e-10 * scale);
  EXPECT_GT(b.velocity[0].x(), -1.0);
  EXPECT_LT(b.velocity[0].x(), 0.5) << "clump 0 was stopped or turned back";
}

TEST(ClumpEngine, TwoClumpsSideBySideAreOneContactOfGrainsThroughTwoMemberPairs)
{
  // Parallel dumbbells 1.99 radii apart: each member presses on the one beside it, two sphere
  // contacts, one contact of grains (the coordination number counts grains).
  SimulationState state;
  add_dumbbell(state, Vec3(0, 0, 0), Quat::Identity());
  add_dumbbell(state, Vec3(0, 1.99 * member_radius, 0), Quat::Identity());
  Simulation sim(std::move(state), law(0.5, 0.0), law(0.0, 0.0), settings(1e-7));
  sim.step();
  const ContactStatistics c = sim.contact_statistics();
  EXPECT_EQ(c.particle_contacts, 2);
  EXPECT_EQ(c.body_contacts, 1);
}

TEST(ClumpEngine, AGeneratedClumpSpecimenHasTheClumpsVolumeAndMoments)
{
  SpecimenSpec spec;
  spec.upper = Vec3(0.01, 0.01, 0.01);
  spec.porosity = 0.6;
  spec.clump_spheres = 3;
  spec.clump_aspect_ratio = 2.0;
  const ClumpTemplate t = clump_template(spec);
  // Three unit members 1 apart in a row (scaled): the volume is the unit sphere's, by design.
  EXPECT_NEAR(t.volume, 4.0 / 3.0 * std::numbers::pi, 1e-9);
  ASSERT_EQ(t.offsets.size(), 3u);
  EXPECT_NEAR(t.enclosing_radius, (t.offsets[2] - t.offsets[0]).norm() / 2 + t.member_radius, 1e-12);
  EXPECT_NEAR(2.0 * t.enclosing_radius / (2.0 * t.member_radius), 2.0, 1e-9) << "aspect ratio";
  const SimulationState state = generate_specimen(spec, density, 1.0, 0.6);
  ASSERT_GT(state.bodies.size(), 10u);
  EXPECT_EQ(state.spheres.size(), 3 * state.bodies.size());
  const auto first = state.first_sphere_of_body();
  double solid = 0.0;
  for (std::size_t b = 0; b < state.bodies.size(); ++b)
  {
    solid += state.bodies.mass[b] / density;
    // Members sit in the body frame along its first principal axis (the smallest moment).
    const double r = state.spheres.radius[first[b]];
    EXPECT_NEAR(state.bodies.inertia[b].x(), density * t.moments.x() * std::pow(r / t.member_radius, 5),
                1e-9 * state.bodies.inertia[b].x());
  }
  // Shrunk to 0.6 of their size: 0.6^3 of the target solid volume.
  const double target = (1.0 - spec.porosity) * 1e-6;
  EXPECT_NEAR(solid / (0.6 * 0.6 * 0.6), target, 0.03 * target);
}
