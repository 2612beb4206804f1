// The capillary bridge of contact.cohesion = capillary against its closed forms: the pull-off
// force 2 pi R gamma cos(theta), the force-gap curve of Willett et al. (2000), the rupture gap, the
// hysteresis of a bridge (formed at touch, broken at the rupture gap), the work needed to pull a
// pair apart, and a free pair that escapes or stays bound as that work says.
#include "engine_fixture.hpp"
#include "contact/law_registry.hpp"
#include "io/contact_law_config.hpp"
#include "io/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double gamma_water = 0.0728, volume_ratio = 0.01;

CapillaryBridge water_bridge(double theta = 0.0)
{
  return CapillaryBridge{gamma_water, theta, volume_ratio, 1e-3};
}

ContactLaw wet_law(double mu, const CapillaryBridge& bridge)
{
  ContactLaw l = law(mu, 0.0);
  l.cohesion = bridge;
  return l;
}

/// Two spheres along z at the given gap (negative = overlap), at rest.
ContactGeometry pair_at_gap(double gap, double r1, double r2)
{
  ContactGeometry g{};
  g.normal = Vec3(0, 0, 1);
  g.overlap = -gap;
  g.effective_radius = r1 * r2 / (r1 + r2);
  g.normal_stiffness = 2e6;
  g.shear_stiffness = 1e6;
  g.dt = 1e-7;
  return g;
}

/// The work (J) to pull a bridge of Derjaguin radius R from touch to gap s: the integral of
/// F0 / (1 + 2.1 S + 10 S^2) ds with s = 2 R sqrt(V*) S, in closed form (an arctangent).
double bridge_work(const CapillaryBridge& b, double R, double gap)
{
  const double scale = 2.0 * R * std::sqrt(volume_ratio);
  const double root = std::sqrt(4.0 * 10.0 * 1.0 - 2.1 * 2.1);
  auto primitive = [&](double S) { return 2.0 / root * std::atan((20.0 * S + 2.1) / root); };
  return b.pull_off_per_radius() * R * scale * (primitive(gap / scale) - primitive(0.0));
}
} // namespace

TEST(CapillaryBridge, PullOffForceIsTwoPiRGammaCosThetaWithTheDerjaguinRadius)
{
  const double r1 = 1e-3, r2 = 0.6e-3, theta = 0.4;
  const CapillaryBridge bridge = water_bridge(theta);
  const double R = 2 * r1 * r2 / (r1 + r2);
  ContactHistory h;
  const double overlap = 1e-9;
  const ContactResult c = evaluate_contact(wet_law(0.3, bridge), pair_at_gap(-overlap, r1, r2), h);
  const double f0 = 2 * std::numbers::pi * R * gamma_water * std::cos(theta);
  EXPECT_NEAR(c.force.z(), 2e6 * overlap - f0, 1e-12);
  EXPECT_DOUBLE_EQ(c.normal_force, 2e6 * overlap); // the spring force stays what it was
  EXPECT_EQ(h.capillary_bridge, 1.0);
}

TEST(CapillaryBridge, ForceFollowsWillettUntilTheRuptureGapThenVanishes)
{
  const double r = 1e-3;
  const CapillaryBridge bridge = water_bridge();
  const double R = r; // equal spheres: 2 r r / 2 r
  const double rupture = (std::cbrt(volume_ratio) + 0.1 * std::cbrt(volume_ratio * volume_ratio)) * R;
  const ContactLaw l = wet_law(0.3, bridge);
  ContactHistory h;
  evaluate_contact(l, pair_at_gap(-1e-9, r, r), h); // touch: the bridge forms
  for (double gap : {1e-6, 2e-5, 1e-4, 0.99 * rupture})
  {
    const double S = 0.5 * gap / std::sqrt(volume_ratio * R * R);
    const double expected = 2 * std::numbers::pi * R * gamma_water / (1 + 2.1 * S + 10 * S * S);
    const ContactResult c = evaluate_contact(l, pair_at_gap(gap, r, r), h);
    EXPECT_NEAR(-c.force.z(), expected, 1e-12 * expected) << "gap " << gap;
    EXPECT_EQ(c.normal_force, 0.0);
  }
  EXPECT_NEAR(bridge.interaction_range(), rupture, 1e-15);
  const ContactResult broken = evaluate_contact(l, pair_at_gap(1.01 * rupture, r, r), h);
  EXPECT_EQ(broken.force.z(), 0.0);
  EXPECT_EQ(h.capillary_bridge, 0.0);
  // Once broken it stays broken until the grains touch again.
  EXPECT_EQ(evaluate_contact(l, pair_at_gap(0.5 * rupture, r, r), h).force.z(), 0.0);
}

TEST(CapillaryBridge, ApproachingGrainsFeelNothingUntilTheyTouch)
{
  const ContactLaw l = wet_law(0.3, water_bridge());
  ContactHistory h;
  for (double gap : {1e-4, 1e-5, 1e-7})
    EXPECT_EQ(evaluate_contact(l, pair_at_gap(gap, 1e-3, 1e-3), h).force.norm(), 0.0);
  EXPECT_TRUE(h.is_zero());
}

TEST(CapillaryBridge, FrictionLimitCarriesTheBridgePullAsLoad)
{
  const double mu = 0.5, overlap = 1e-8, r = 1e-3;
  const CapillaryBridge bridge = water_bridge();
  ContactGeometry g = pair_at_gap(-overlap, r, r);
  g.relative_velocity = Vec3(0.05, 0, 0);
  ContactHistory h;
  const ContactLaw l = wet_law(mu, bridge);
  for (int n = 0; n < 20000; ++n)
    evaluate_contact(l, g, h);
  const double load = 2e6 * overlap + bridge.pull_off_per_radius() * r;
  EXPECT_NEAR(h.shear_force.norm(), mu * load, 1e-12 * mu * load);
  // Across a gap the grains can slide freely: no shear spring.
  evaluate_contact(l, pair_at_gap(1e-6, r, r), h);
  EXPECT_EQ(h.shear_force.norm(), 0.0);
}

TEST(CapillaryBridge, WorkToSeparateMatchesTheClosedForm)
{
  // A quasi-static pull from touch to rupture, the force integrated by the trapezoid rule.
  const double r = 1e-3;
  const CapillaryBridge bridge = water_bridge();
  const ContactLaw l = wet_law(0.3, bridge);
  ContactHistory h;
  evaluate_contact(l, pair_at_gap(-1e-12, r, r), h);
  const double rupture = bridge.rupture_per_radius() * r;
  const int n = 200000;
  double work = 0.0, previous = bridge.pull_off_per_radius() * r;
  for (int k = 1; k <= n; ++k)
  {
    const double gap = rupture * (k == n ? 1.0 - 1e-12 : double(k) / n);
    const double f = -evaluate_contact(l, pair_at_gap(gap, r, r), h).force.z();
    work += 0.5 * (f + previous) * rupture / n;
    previous = f;
  }
  EXPECT_NEAR(work, bridge_work(bridge, r, rupture), 1e-6 * work);
}

namespace
{
struct FreePair
{
  double largest_gap = 0.0;
  double final_speed = 0.0; ///< m/s, relative, along the line of centres
  bool bridge_holds = false;
};

/// Two equal spheres touching with the spring balancing the pull, moving apart at relative
/// speed v: no gravity, no damping, so the bridge's work decides whether they escape.
FreePair free_pair(double r, double v, const CapillaryBridge& bridge, int steps)
{
  const double kn = std::numbers::pi * r * r * emod / (2 * r);
  const double overlap = bridge.pull_off_per_radius() * r / kn;
  SimulationState p;
  p.add_sphere(Vec3(-(r - 0.5 * overlap), 0, 0), r, density, 1.0);
  p.add_sphere(Vec3(r - 0.5 * overlap, 0, 0), r, density, 1.0);
  p.bodies.velocity[0] = Vec3(-0.5 * v, 0, 0);
  p.bodies.velocity[1] = Vec3(0.5 * v, 0, 0);
  Simulation sim(std::move(p), wet_law(0.0, bridge), law(0.0, 0.0), settings(2e-8));
  FreePair out;
  for (int n = 0; n < steps; ++n)
  {
    sim.step();
    const double gap = (sim.bodies().position[1] - sim.bodies().position[0]).norm() - 2 * r;
    out.largest_gap = std::max(out.largest_gap, gap);
  }
  out.final_speed = sim.bodies().velocity[1].x() - sim.bodies().velocity[0].x();
  out.bridge_holds = !sim.state().contacts.pairs.history[0].is_zero();
  return out;
}
} // namespace

TEST(CapillaryBridge, FreePairEscapesWithTheKineticEnergyLeftAfterTheBridgeWork)
{
  const double r = 1e-3, v = 0.2;
  const CapillaryBridge bridge = water_bridge();
  const double reduced_mass = 0.5 * sphere_mass(r);
  const double f0 = bridge.pull_off_per_radius() * r;
  const double kn = std::numbers::pi * r * emod / 2;
  // The pull's work in overlap (F0 over the overlap F0/kn, less the spring's F0^2/2kn) and across
  // the gap up to rupture.
  const double work = 0.5 * f0 * f0 / kn + bridge_work(bridge, r, bridge.rupture_per_radius() * r);
  const double expected = std::sqrt(v * v - 2 * work / reduced_mass);
  const FreePair pair = free_pair(r, v, bridge, 100000);
  EXPECT_GT(pair.largest_gap, bridge.rupture_per_radius() * r);
  EXPECT_FALSE(pair.bridge_holds);
  EXPECT_NEAR(pair.final_speed, expected, 2e-3 * expected);
  EXPECT_LT(pair.final_speed, 0.9 * v); // the bridge took a real share
}

TEST(CapillaryBridge, SlowPairStaysBoundAndTurnsWhereTheBridgeWorkEqualsItsKineticEnergy)
{
  const double r = 1e-3, v = 0.08;
  const CapillaryBridge bridge = water_bridge();
  const double energy = 0.5 * 0.5 * sphere_mass(r) * v * v;
  const double rupture = bridge.rupture_per_radius() * r;
  ASSERT_LT(energy, bridge_work(bridge, r, rupture));
  double lo = 0.0, hi = rupture; // the turning gap, by bisection on the closed form
  for (int k = 0; k < 100; ++k)
    (bridge_work(bridge, r, 0.5 * (lo + hi)) < energy ? lo : hi) = 0.5 * (lo + hi);
  const FreePair pair = free_pair(r, v, bridge, 200000);
  EXPECT_TRUE(pair.bridge_holds);
  EXPECT_NEAR(pair.largest_gap, lo, 5e-3 * lo);
}

TEST(CapillaryBridge, ConfigTurnsItOnForGrainsOnlyAndPacksDry)
{
  Parameters p;
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(make_contact_law(p, ContactKind::ParticleParticle).cohesion));
  p.set("contact.cohesion", std::string("capillary"));
  p.set("material.surface_tension", 0.05);
  const ContactLaw grains = make_contact_law(p, ContactKind::ParticleParticle);
  ASSERT_TRUE(std::holds_alternative<CapillaryBridge>(grains.cohesion));
  EXPECT_DOUBLE_EQ(std::get<CapillaryBridge>(grains.cohesion).surface_tension(), 0.05);
  EXPECT_DOUBLE_EQ(std::get<CapillaryBridge>(grains.cohesion).largest_radius(), 0.5 * 2.15e-3);
  EXPECT_GT(grains.interaction_range(), 0.0);
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(make_contact_law(p, ContactKind::ParticleWall).cohesion));
}
