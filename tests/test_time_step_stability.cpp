// How large a time step the engine survives on a dense, confined packing of real-size grains at
// 160 kPa. The automatic step is solver.safety_factor times a single-contact estimate
// (estimate_time_step), but a grain in a packing has several contacts, so the real limit of a
// packing is found by trying: shake a consolidated specimen (random velocities and spins worth a
// tenth of its elastic energy), hold the walls still and watch the kinetic energy. A stable step
// lets friction and damping drain it (the survey below: 0.1-0.8 % left after 20 000 steps for
// factors 0.8 to 1.5, three shakes each, with and without local damping); an unstable one keeps
// the grains rattling (8-22 % left at 1.7-2.0) or throws the packing apart (2.0 with damping,
// 3.0). The survey's table is in docs/time_step.md.
#include "integrate/time_step.hpp"
#include "packing_box.hpp"
#include "io/parameters.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "protocol/specimen_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

using namespace shearbox;

namespace
{
struct Outcome
{
  double kinetic_left = 0.0;  ///< kinetic energy after the run / right after the shake
  double elastic_lowest = 0.0; ///< lowest elastic energy during the run / before the shake
};

/// A consolidated 12 x 12 x 12 mm specimen of real-size grains (about 400) at 160 kPa, shaken,
/// then `steps` steps at `factor` times the critical estimate with local damping `alpha`;
/// `shake_seed` draws the random velocities and spins. `p` may choose the contact laws; the
/// specimen is prepared at its automatic step.
Outcome shake_at(double factor, double alpha, std::int64_t steps, std::uint64_t shake_seed = 7,
                 Parameters p = {})
{
  DirectShearProtocol test(shearbox::testing::packing_box_160kPa(std::move(p)));
  test.generate();
  test.equilibrate();
  test.consolidate();
  Simulation& sim = test.simulation();
  for (Wall& w : sim.walls())
    w.velocity = Vec3::Zero();
  sim.set_local_damping(alpha);
  sim.set_time_step(factor * test.result().info.critical_time_step);

  Bodies& particles = sim.bodies();
  const double elastic_start = sim.energy().elastic;
  SeededRandom random(shake_seed);
  auto random_vector = [&] { return Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)); };
  for (std::size_t i = 0; i < particles.size(); ++i)
  {
    particles.velocity[i] = random_vector();
    particles.spin[i] = random_vector() / sim.spheres().radius[i];
  }
  const double scale = std::sqrt(0.1 * elastic_start / sim.energy().kinetic);
  for (std::size_t i = 0; i < particles.size(); ++i)
  {
    particles.velocity[i] *= scale;
    particles.spin[i] *= scale;
  }
  const double kinetic_start = sim.energy().kinetic;

  Outcome out;
  out.elastic_lowest = 1.0;
  for (std::int64_t k = 0; k < steps; k += 100)
  {
    sim.run(100);
    out.elastic_lowest = std::min(out.elastic_lowest, sim.energy().elastic / elastic_start);
  }
  out.kinetic_left = sim.energy().kinetic / kinetic_start;
  return out;
}

bool stable(const Outcome& o) { return o.kinetic_left < 0.05 && o.elastic_lowest > 0.5; }

double default_safety_factor() { return Parameters().real("solver.safety_factor"); }
} // namespace

TEST(TimeStepStability, TwiceTheDefaultSafetyFactorIsStillStable)
{
  // With and without PFC's local damping (damping makes the step less stable, not more).
  for (double alpha : {0.0, 0.5})
  {
    const Outcome o = shake_at(2.0 * default_safety_factor(), alpha, 20000);
    EXPECT_TRUE(stable(o)) << "alpha " << alpha << ": kinetic energy left " << o.kinetic_left
                           << ", lowest elastic energy " << o.elastic_lowest;
  }
}

TEST(TimeStepStability, ThreeTimesTheEstimateThrowsThePackingApart)
{
  // The same check sees an unstable step, so the margin above is a measurement.
  const Outcome o = shake_at(3.0, 0.5, 2000);
  EXPECT_FALSE(stable(o)) << "kinetic energy left " << o.kinetic_left << ", lowest elastic energy "
                          << o.elastic_lowest;
  EXPECT_LT(o.elastic_lowest, 0.5);
}

/// The damped rolling law at full damping (eta_r = 1): its dashpot weighs the rolling inertia
/// about the contact point, so it damps a grain's own spin at 1.32 times eta_r.
Parameters full_rolling_damping()
{
  Parameters p;
  p.set("contact.rolling", std::string("linear_damped"));
  p.set("material.rolling_damping", 1.0);
  return p;
}

TEST(TimeStepStability, TheEstimateLowersTheStepForTheRollingDashpot)
{
  // A lone sphere: its rotation (I = 2/5 m r^2 under 2 k_s r^2) sets the undamped step, and the
  // rolling dashpot at eta_r gives that motion xi = eta_r sqrt(7/4).
  SimulationState state;
  state.add_sphere(Vec3::Zero(), 1e-3, 2600.0, 1.0);
  const ContactStiffness stiffness{2e9, 1.0};
  const double undamped = estimate_time_step(state, stiffness).critical;
  const double damped = estimate_time_step(state, stiffness, {0.0, 0.0, 1.0}).critical;
  EXPECT_NEAR(damped / undamped, damped_step_factor(std::sqrt(7.0 / 4.0)), 1e-12);
  EXPECT_NEAR(damped_step_factor(std::sqrt(7.0 / 4.0)), 0.3355, 1e-4);
  EXPECT_EQ(damped_step_factor(0.0), 1.0); // no dashpot: the step is the undamped one, bit for bit
  // The viscous normal dashpot at beta_n = 1 lowers the translational step sqrt(m / k_n) by
  // sqrt(2) - 1, below the undamped rotational one sqrt(m / (5 k_s)).
  const double viscous = estimate_time_step(state, stiffness, {1.0, 0.0, 0.0}).critical;
  EXPECT_NEAR(viscous / undamped, (std::sqrt(2.0) - 1.0) / std::sqrt(0.2), 1e-12);
}

TEST(TimeStepStability, FullRollingDampingSettlesAtTheAutomaticStep)
{
  // The specimen is prepared at the automatic step with the dashpot on (before the estimate knew
  // of it, equilibration and consolidation ran to their step limits), and a shake dies out.
  const Outcome o = shake_at(default_safety_factor(), 0.5, 20000, 7, full_rolling_damping());
  EXPECT_TRUE(stable(o)) << "kinetic energy left " << o.kinetic_left << ", lowest elastic energy "
                         << o.elastic_lowest;
}

TEST(TimeStepStability, FullRollingDampingAtTheUndampedStepDoesNotSettle)
{
  // The same packing at the step the undamped estimate gives: the dashpot itself is unstable, so
  // the margin above is a measurement.
  const double undamped_step = default_safety_factor() / damped_step_factor(std::sqrt(7.0 / 4.0));
  const Outcome o = shake_at(undamped_step, 0.5, 20000, 7, full_rolling_damping());
  EXPECT_FALSE(stable(o)) << "kinetic energy left " << o.kinetic_left << ", lowest elastic energy "
                          << o.elastic_lowest;
}

// The survey behind docs/time_step.md's table (minutes; run it by hand after a change to the
// contact law or the integrator):
//   build/tests/shearbox_tests --gtest_also_run_disabled_tests --gtest_filter='*Survey*'
TEST(TimeStepStability, DISABLED_Survey)
{
  std::printf("factor alpha shake_seed kinetic_left elastic_lowest stable\n");
  for (double factor : {0.8, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.7, 2.0})
    for (double alpha : {0.0, 0.5})
      for (std::uint64_t seed : {7u, 8u, 9u})
      {
        const Outcome o = shake_at(factor, alpha, 20000, seed);
        std::printf("%.2f %.1f %llu %.4f %.4f %s\n", factor, alpha, (unsigned long long)seed,
                    o.kinetic_left, o.elastic_lowest, stable(o) ? "yes" : "NO");
        std::fflush(stdout);
      }
}
