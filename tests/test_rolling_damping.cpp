// Viscous rolling damping (contact.rolling = linear_damped, Ai et al. 2011 type C) against the
// damped oscillator: a rolling spring with a body of rolling inertia I_r on it rings at
// sqrt(k_r / I_r) and its amplitude falls by exp(-2 pi eta / sqrt(1 - eta^2)) per period; at the
// limit moment the dashpot is off.
#include "engine_fixture.hpp"
#include "contact/law_registry.hpp"
#include "io/contact_law_config.hpp"
#include "io/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
ContactLaw damped_rolling(double mu_r, double eta)
{
  return ContactLaw{NormalLinear{}, NoDamping{}, TangentialCoulomb{0.0},
                    RollingLinearDamped{RollingLinear{mu_r}, eta}};
}

ContactGeometry rolling_contact(double inertia)
{
  ContactGeometry g{};
  g.normal = Vec3(0, 0, 1);
  g.overlap = 1e-6;
  g.effective_radius = 5e-4;
  g.normal_stiffness = 2e6;
  g.shear_stiffness = 1e6;
  g.rolling_inertia = inertia;
  g.dt = 1e-8;
  return g;
}

/// Rings a body of rolling inertia I_r on the contact's rolling spring (relative spin about x)
/// and returns the successive peaks of the spring moment.
std::vector<double> moment_peaks(double eta, double inertia, int steps)
{
  const ContactLaw l = damped_rolling(100.0, eta); // a limit far above the ringing
  ContactGeometry g = rolling_contact(inertia);
  ContactHistory h;
  double spin = 1.0, previous = 0.0, before = 0.0;
  std::vector<double> peaks;
  for (int n = 0; n < steps; ++n)
  {
    g.relative_spin = Vec3(spin, 0, 0);
    const ContactResult c = evaluate_contact(l, g, h);
    spin += c.moment.x() / inertia * g.dt;
    const double m = std::abs(h.rolling_moment.x());
    if (n > 1 && previous > m && previous > before)
      peaks.push_back(previous);
    before = previous;
    previous = m;
  }
  return peaks;
}
} // namespace

TEST(RollingDamping, RollingOscillationDecaysAtTheDampedRate)
{
  const double inertia = 1e-11;
  const double kr = 1e6 * 5e-4 * 5e-4;
  const double period = 2 * std::numbers::pi / std::sqrt(kr / inertia); // undamped
  for (double eta : {0.05, 0.2})
  {
    const double damped_period = period / std::sqrt(1 - eta * eta);
    const int steps = int(6 * damped_period / 1e-8);
    const std::vector<double> peaks = moment_peaks(eta, inertia, steps);
    ASSERT_GE(peaks.size(), 8u) << "eta " << eta;
    // |M| peaks twice per period: the ratio of peaks one period apart.
    const double ratio = peaks[4] / peaks[2];
    const double expected = std::exp(-2 * std::numbers::pi * eta / std::sqrt(1 - eta * eta));
    EXPECT_NEAR(ratio, expected, 2e-3) << "eta " << eta;
  }
  // Without damping the ringing keeps its amplitude.
  const std::vector<double> undamped = moment_peaks(0.0, inertia, int(6 * period / 1e-8));
  ASSERT_GE(undamped.size(), 8u);
  EXPECT_NEAR(undamped[6] / undamped[2], 1.0, 1e-3);
}

TEST(RollingDamping, DashpotIsOffWhileTheMomentIsAtItsLimit)
{
  const double mu_r = 0.1;
  const ContactLaw l = damped_rolling(mu_r, 0.5);
  ContactGeometry g = rolling_contact(1e-11);
  g.relative_spin = Vec3(50.0, 0, 0);
  ContactHistory h;
  ContactResult c;
  for (int n = 0; n < 20000; ++n)
    c = evaluate_contact(l, g, h);
  const double limit = mu_r * g.effective_radius * g.normal_stiffness * g.overlap;
  EXPECT_NEAR(h.rolling_moment.norm(), limit, 1e-12 * limit);
  EXPECT_EQ(c.moment, h.rolling_moment); // no dashpot on top of the limit
  // Below the limit the dashpot opposes the relative spin.
  ContactHistory fresh;
  const ContactResult first = evaluate_contact(l, g, fresh);
  EXPECT_LT((first.moment - fresh.rolling_moment).x(), 0.0);
}

TEST(RollingDamping, SphereRockingOnAFloorLosesItsEnergyOnlyWithTheDashpot)
{
  // A grain resting on a floor (at its equilibrium overlap), set rocking by a small spin. Limits
  // far above the motion keep every spring elastic: the undamped law keeps the energy, the
  // damped one takes it out.
  auto energy_lost = [](bool damped)
  {
    const double r = 1e-3, g = 9.81;
    const double overlap = sphere_mass(r) * g / (std::numbers::pi * r * emod);
    SimulationState p;
    p.add_sphere(Vec3(0, 0, r - overlap), r, density, 1.0);
    p.bodies.spin[0] = Vec3(1e-3, 0, 0);
    p.walls = {floor_wall()};
    const ContactLaw grains = law(100.0, 100.0);
    ContactLaw wall = grains;
    if (damped)
      wall.rolling = RollingLinearDamped{RollingLinear{100.0}, 0.3};
    Simulation sim(std::move(p), grains, wall, settings(2e-8, g));
    const double spin_energy = 0.5 * sim.bodies().inertia[0].x() * 1e-6;
    sim.step();
    const double e0 = sim.energy().total();
    sim.run(20000);
    return (e0 - sim.energy().total()) / spin_energy;
  };
  EXPECT_NEAR(energy_lost(false), 0.0, 0.02);
  EXPECT_GT(energy_lost(true), 0.8);
}

TEST(RollingDamping, ConfigChoosesTheDampedLawByName)
{
  Parameters p;
  p.set("contact.rolling", std::string("linear_damped"));
  p.set("material.rolling_damping", 0.2);
  const ContactLaw l = make_contact_law(p, ContactKind::ParticleParticle);
  ASSERT_TRUE(std::holds_alternative<RollingLinearDamped>(l.rolling));
  EXPECT_DOUBLE_EQ(std::get<RollingLinearDamped>(l.rolling).damping_ratio, 0.2);
  EXPECT_DOUBLE_EQ(std::get<RollingLinearDamped>(l.rolling).spring.rolling_friction, 0.25);
}
