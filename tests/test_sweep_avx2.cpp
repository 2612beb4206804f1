// The AVX2 and AVX-512 kernels (engine/sweep_avx2.hpp, sweep_avx512.hpp) against the engine's
// scalar loop: a crowded,
// violently moving cloud of unequal spheres under the reference law, run with each, must end in
// the same bits (positions, velocities, spins, every contact's history), for one and two
// threads, and for lone spheres and clumps alike. The cloud is made to take every branch the
// kernel mirrors: contacts opening and closing, sliding, rolling at its limit, springs turned
// into a tilted plane, and turns about the normal large enough for the library's cos and sin;
// and the spheres' update under gravity and local damping, four at a time.
#include "engine/sweep_avx2.hpp"
#include "engine/sweep_avx512.hpp"
#include "engine_fixture.hpp"
#include "model/clump_shape.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double mu = 0.3;
constexpr double mu_r = 0.25;
constexpr double dt = 2e-7;

ContactLaw reference_law()
{
  return ContactLaw{NormalLinear{}, NoDamping{}, TangentialCoulomb{mu}, RollingLinear{mu_r}};
}

/// 729 spheres (R 0.95-1.02 mm) on a 2 mm lattice, shaken by up to 20 um, so that about one
/// neighbour pair in five overlaps (by up to 40 um), with random velocities up to 2 m/s and spins
/// up to 12 000 rad/s (turns of up to 2.4 mrad a step about a contact normal). With `clumps`,
/// every third body is a two-sphere clump of the same reach, turned at random.
Simulation cloud(KernelSet kernels, unsigned threads, bool clumps,
                 const ContactLaw& law = reference_law())
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> radius(0.95e-3, 1.02e-3);
  SimulationState state;
  int n = 0;
  for (int x = 0; x < 9; ++x)
    for (int y = 0; y < 9; ++y)
      for (int z = 0; z < 9; ++z, ++n)
      {
        const Vec3 at = 2e-3 * Vec3(x, y, z) + 20e-6 * Vec3(unit(rng), unit(rng), unit(rng));
        const double r = radius(rng);
        if (clumps && n % 3 == 0)
        {
          const std::vector<double> radii{0.7 * r, 0.6 * r};
          const ClumpMassProperties c =
            clump_mass_properties({Vec3(-0.3 * r, 0, 0), Vec3(0.4 * r, 0, 0)}, radii);
          const Quat turned(
            Eigen::AngleAxisd(3.0 * unit(rng), Vec3(unit(rng), unit(rng), 1.0).normalized()));
          state.add_clump(at, turned, c.member_offsets, radii, c.volume, c.principal_moments,
                          density, 1.0);
        }
        else
          state.add_sphere(at, r, density, 1.0);
      }
  SimulationSettings s = settings(dt, 9.81, threads);
  s.local_damping = 0.5; // the reference's: the sphere update's branches on the sign of v
  s.vector_kernels = kernels != KernelSet::scalar;
  Simulation sim(std::move(state), law, law, s);
  sim.set_kernels(kernels);
  if (sim.kernels() != kernels)
    ADD_FAILURE() << "the " << kernel_set_name(kernels) << " kernels do not run (SHEARBOX_KERNELS?)";
  Bodies& bodies = sim.bodies();
  for (std::size_t b = 0; b < bodies.size(); ++b)
  {
    bodies.velocity[b] = 2.0 * Vec3(unit(rng), unit(rng), unit(rng));
    bodies.spin[b] = 12000.0 * Vec3(unit(rng), unit(rng), unit(rng));
    bodies.angular_momentum[b] = bodies.spin[b] / bodies.inv_inertial_moment[b].x();
  }
  return sim;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

/// Every contact's history and touching flag, in table order.
bool same_contacts(const ContactTable& a, const ContactTable& b)
{
  return a.other == b.other && a.touching == b.touching &&
         std::memcmp(a.history.data(), b.history.data(), a.size() * sizeof(ContactHistory)) == 0;
}

struct Branches
{
  int sliding = 0, rolling_at_limit = 0, opened = 0;
};

/// Runs both engines side by side, comparing them after every step, and counts on the scalar
/// one the branches the cloud took.
Branches run_and_compare(Simulation& scalar, Simulation& vector, int steps)
{
  Branches seen;
  Snapshot snapshot;
  for (int k = 0; k < steps; ++k)
  {
    const ContactTable before = scalar.state().contacts.pairs;
    scalar.step();
    vector.step();
    const ContactTable& after = scalar.state().contacts.pairs;
    if (after.other == before.other)
      for (std::size_t p = 0; p < after.size(); ++p)
        seen.opened += before.touching[p] && !after.touching[p];
    // At its limit a spring was scaled to it: |F_s| = mu F_n, |M_r| = mu_r R F_n to round-off.
    scalar.fill_snapshot(snapshot, {});
    for (std::size_t c = 0; c < snapshot.normal_force.size(); ++c)
    {
      const double fn = snapshot.normal_force[c];
      const auto [i, j] = snapshot.contact_pair[c];
      const double ri = snapshot.radius[std::size_t(i)], rj = snapshot.radius[std::size_t(j)];
      seen.sliding += fn > 0.0 && snapshot.shear_force[c].norm() >= (1.0 - 1e-12) * mu * fn;
      seen.rolling_at_limit +=
        fn > 0.0 && snapshot.rolling_moment[c].norm() >= (1.0 - 1e-12) * mu_r * ri * rj / (ri + rj) * fn;
    }
    if (!same_bits(scalar.bodies().position, vector.bodies().position) ||
        !same_bits(scalar.bodies().velocity, vector.bodies().velocity) ||
        !same_bits(scalar.bodies().spin, vector.bodies().spin) ||
        !same_contacts(scalar.state().contacts.pairs, vector.state().contacts.pairs))
    {
      ADD_FAILURE() << "the " << kernel_set_name(vector.kernels())
                    << " kernels' state differs from the scalar loop's after step " << k + 1;
      return seen;
    }
  }
  return seen;
}
/// The cloud of lone spheres, then of clumps on two threads, with the given kernels.
void expect_the_scalar_loops_bits(KernelSet kernels)
{
  Simulation scalar = cloud(KernelSet::scalar, 1, false);
  Simulation vector = cloud(kernels, 1, false);
  Branches seen = run_and_compare(scalar, vector, 300);
  EXPECT_GT(seen.opened, 50);
  EXPECT_GT(seen.sliding, 1000);
  EXPECT_GT(seen.rolling_at_limit, 1000);
  Simulation scalar_two = cloud(KernelSet::scalar, 1, false);
  Simulation vector_two = cloud(kernels, 2, false);
  run_and_compare(scalar_two, vector_two, 100);
  Simulation scalar_clumps = cloud(KernelSet::scalar, 1, true);
  Simulation vector_clumps = cloud(kernels, 2, true);
  seen = run_and_compare(scalar_clumps, vector_clumps, 100);
  EXPECT_TRUE(vector_clumps.has_clumps());
  EXPECT_GT(seen.opened, 50);
  EXPECT_GT(seen.sliding, 1000);
}
} // namespace

TEST(SweepAvx2, GivesTheScalarLoopsBitsForLoneSpheresClumpsAndTwoThreads)
{
  if (!sweep_avx2::available())
    GTEST_SKIP() << "no AVX2 on this CPU or in this build: the engine runs its scalar loop";
  expect_the_scalar_loops_bits(KernelSet::avx2);
}

TEST(SweepAvx512, GivesTheScalarLoopsBitsForLoneSpheresClumpsAndTwoThreads)
{
  if (!sweep_avx512::available())
    GTEST_SKIP() << "no AVX-512 on this CPU or in this build: the engine runs the AVX2 kernel";
  expect_the_scalar_loops_bits(KernelSet::avx512);
}

TEST(SweepAvx2, MovesTheSpheresOfAnotherLawToTheScalarLoopsBits)
{
  if (!sweep_avx2::available())
    GTEST_SKIP() << "no AVX2 on this CPU or in this build: the engine runs its scalar loop";
  // Dashpots and no rolling resistance: the scalar pair loop, the motion kernel.
  const ContactLaw dashpots{NormalLinear{}, ViscousDamping{0.3, 0.3}, TangentialCoulomb{mu}, NoRolling{}};
  Simulation scalar = cloud(KernelSet::scalar, 1, false, dashpots);
  Simulation vector = cloud(KernelSet::avx2, 2, false, dashpots);
  const Branches seen = run_and_compare(scalar, vector, 200);
  EXPECT_GT(seen.sliding, 1000);
}

TEST(SweepAvx2, AFrictionlessLawWithoutRollingResistanceGivesTheScalarLoopsBitsAndZeroSprings)
{
  // The generation's law and the reference's smooth walls: the laws skip their springs at a zero
  // coefficient (TangentialCoulomb::update, RollingLinear::update) and the kernels must store the
  // same +0, not a limited spring's signed zeros.
  const ContactLaw smooth{NormalLinear{}, NoDamping{}, TangentialCoulomb{0.0}, RollingLinear{0.0}};
  for (const KernelSet kernels : {KernelSet::avx2, KernelSet::avx512})
  {
    if (!(kernels == KernelSet::avx2 ? sweep_avx2::available() : sweep_avx512::available()))
      continue;
    Simulation scalar = cloud(KernelSet::scalar, 1, false, smooth);
    Simulation vector = cloud(kernels, 2, false, smooth);
    run_and_compare(scalar, vector, 100);
    const ContactTable& pairs = vector.state().contacts.pairs;
    int touching = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p)
    {
      touching += pairs.touching[p];
      for (const Vec3& v : {pairs.history[p].shear_force, pairs.history[p].rolling_moment})
        for (int k = 0; k < 3; ++k)
          ASSERT_TRUE(v[k] == 0.0 && !std::signbit(v[k])) << kernel_set_name(kernels) << " pair " << p;
    }
    EXPECT_GT(touching, 100) << "the cloud must hold contacts";
  }
}
