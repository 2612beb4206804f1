// Closed-form checks of each slot of the rolling resistance linear law, evaluated directly.
#include "contact/contact_law.hpp"
#include "io/contact_law_config.hpp"
#include "contact/stiffness.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace shearbox;

namespace
{
constexpr double kn = 2.0e6, ks = 1.0e6, dt = 1e-7;

ContactGeometry pressed(double overlap, double effective_radius)
{
  ContactGeometry g{};
  g.normal = Vec3(0, 0, 1);
  g.overlap = overlap;
  g.relative_velocity = Vec3::Zero();
  g.relative_spin = Vec3::Zero();
  g.effective_radius = effective_radius;
  g.effective_mass = 1e-5;
  g.normal_stiffness = kn;
  g.shear_stiffness = ks;
  g.dt = dt;
  return g;
}

ContactLaw rolling_resistance_linear(double mu, double mu_r)
{
  return ContactLaw{NormalLinear{}, NoDamping{}, TangentialCoulomb{mu}, RollingLinear{mu_r}};
}
} // namespace

TEST(ContactLaw, NormalForceIsLinearWithoutTension)
{
  ContactLaw law = rolling_resistance_linear(0.3, 0.25);
  ContactHistory h;
  const ContactResult r = evaluate_contact(law, pressed(1e-6, 5e-4), h);
  EXPECT_DOUBLE_EQ(r.normal_force, kn * 1e-6);
  EXPECT_DOUBLE_EQ(r.force.z(), kn * 1e-6);
  ContactHistory h2;
  EXPECT_EQ(evaluate_contact(law, pressed(-1e-6, 5e-4), h2).normal_force, 0.0);
}

TEST(ContactLaw, ShearSpringGrowsWithSlopeKsThenSlipsAtMuFn)
{
  const double mu = 0.3, overlap = 1e-6, v = 0.01;
  ContactLaw law = rolling_resistance_linear(mu, 0.0);
  ContactGeometry g = pressed(overlap, 5e-4);
  g.relative_velocity = Vec3(v, 0, 0);
  ContactHistory h;
  const double limit = mu * kn * overlap;
  const int steps_to_slip = int(limit / (ks * v * dt));
  for (int n = 1; n <= 2 * steps_to_slip; ++n)
  {
    const ContactResult r = evaluate_contact(law, g, h);
    const double expected = std::min(ks * v * dt * n, limit);
    ASSERT_NEAR(-r.force.x(), expected, 1e-12 * limit) << "step " << n;
    ASSERT_LE(std::hypot(r.force.x(), r.force.y()), limit * (1 + 1e-12));
  }
}

TEST(ContactLaw, ShearForceFollowsTheRotatedContactPlaneKeepingItsMagnitude)
{
  ContactLaw law = rolling_resistance_linear(10.0, 0.0);
  ContactGeometry g = pressed(1e-6, 5e-4);
  ContactHistory h;
  h.shear_force = Vec3(0.2, 0, 0);
  const double angle = 0.01;
  g.normal = Vec3(std::sin(angle), 0, std::cos(angle));
  evaluate_contact(law, g, h);
  EXPECT_NEAR(h.shear_force.dot(g.normal), 0.0, 1e-15);
  EXPECT_NEAR(h.shear_force.norm(), 0.2, 1e-12);
}

TEST(ContactLaw, RollingMomentSlopeIsKsRbarSquaredAndCapIsMuRRbarFn)
{
  const double rbar = 4e-4, mu_r = 0.25, overlap = 2e-6, spin = 2.0;
  ContactLaw law = rolling_resistance_linear(0.3, mu_r);
  ContactGeometry g = pressed(overlap, rbar);
  g.relative_spin = Vec3(0, spin, 3.0); // the twist part (about the normal) must not count
  const double kr = ks * rbar * rbar;
  const double cap = mu_r * rbar * kn * overlap;
  ContactHistory h;
  const int steps_to_cap = int(cap / (kr * spin * dt));
  ASSERT_GT(steps_to_cap, 10);
  for (int n = 1; n <= 2 * steps_to_cap; ++n)
  {
    const ContactResult r = evaluate_contact(law, g, h);
    ASSERT_NEAR(-r.moment.y(), std::min(kr * spin * dt * n, cap), 1e-12 * cap) << "step " << n;
    ASSERT_DOUBLE_EQ(r.moment.x(), 0.0);
    ASSERT_NEAR(r.moment.z(), 0.0, 1e-18);
  }
}

TEST(ContactLaw, WallContactUsesTheParticleRadiusAsEffectiveRadius)
{
  // At a wall 1/R = 1/R1 + 1/inf: the rolling cap is mu_r R1 F_n.
  const double r1 = 6e-4, mu_r = 0.25, overlap = 1e-6;
  ContactLaw law = rolling_resistance_linear(0.0, mu_r);
  ContactGeometry g = pressed(overlap, r1);
  g.relative_spin = Vec3(50.0, 0, 0);
  ContactHistory h;
  for (int n = 0; n < 100000; ++n)
    evaluate_contact(law, g, h);
  EXPECT_NEAR(h.rolling_moment.norm(), mu_r * r1 * kn * overlap, 1e-12);
  EXPECT_LT(h.rolling_moment.x(), 0.0);
}

TEST(ContactLaw, ViscousDashpotOpposesNormalApproachWithCriticalFraction)
{
  const double beta = 0.2;
  ContactLaw law{NormalLinear{}, ViscousDamping{beta, 0.0}, TangentialCoulomb{0.3}, NoRolling{}};
  ContactGeometry g = pressed(1e-6, 5e-4);
  g.relative_velocity = Vec3(0, 0, -0.05); // approaching
  ContactHistory h;
  const ContactResult r = evaluate_contact(law, g, h);
  const double c = 2 * beta * std::sqrt(g.effective_mass * kn);
  EXPECT_NEAR(r.force.z(), kn * 1e-6 + c * 0.05, 1e-12);
}

TEST(ContactStiffness, DeformabilityMethodMatchesPfc)
{
  const ContactStiffness k{2e9, 1.5};
  // k_n = pi r^2 E* / (R1 + R2), r = min(R1, R2); at a wall r = R1, L = R1.
  EXPECT_NEAR(k.normal_particle_particle(6e-4, 1e-3), M_PI * 36e-8 * 2e9 / 1.6e-3, 1e-6);
  EXPECT_NEAR(k.normal_particle_wall(6e-4), M_PI * 6e-4 * 2e9, 1e-6);
  EXPECT_NEAR(k.shear(3e6), 2e6, 1e-9);
}

TEST(LawRegistry, BuildsTheNamedSlotsAndRefusesUnknownNames)
{
  Parameters p;
  const ContactLaw wall = make_contact_law(p, ContactKind::ParticleWall);
  EXPECT_DOUBLE_EQ(std::get<TangentialCoulomb>(wall.tangential).friction, 0.0); // Table 2
  const ContactLaw ball = make_contact_law(p, ContactKind::ParticleParticle);
  EXPECT_DOUBLE_EQ(std::get<TangentialCoulomb>(ball.tangential).friction, 0.3);
  EXPECT_DOUBLE_EQ(std::get<RollingLinear>(ball.rolling).rolling_friction, 0.25);
  EXPECT_TRUE(std::holds_alternative<NoDamping>(ball.damping)); // zero dashpots cost nothing
  p.set("material.normal_damping", 0.1);
  EXPECT_TRUE(std::holds_alternative<ViscousDamping>(make_contact_law(p, ContactKind::ParticleParticle).damping));
  p.set("contact.rolling", std::string("none"));
  EXPECT_TRUE(std::holds_alternative<NoRolling>(make_contact_law(p, ContactKind::ParticleParticle).rolling));
  EXPECT_THROW(p.set("contact.rolling", std::string("hertz")), ConfigError);
}
