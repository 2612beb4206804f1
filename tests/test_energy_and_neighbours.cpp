// Energy balance of undamped systems and the neighbour lists against brute force.
#include "engine_fixture.hpp"
#include "neighbour/neighbour_list.hpp"
#include "protocol/shear_box.hpp"
#include "protocol/specimen_generator.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
/// 64 spheres on a lattice in a closed 12 mm box, random velocities, gravity on.
Simulation gas_in_a_box(double mu, double mu_r)
{
  const ShearBox box = make_shear_box(ShearBoxGeometry{0.012, 0.012, 0.012, 0.003, 0.005});
  SimulationState p;
  SeededRandom random(7);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
      {
        const double r = random.uniform(1.1e-3, 1.4e-3); // nearly touching: many collisions
        p.add_sphere(Vec3(0.0015 + 0.003 * i, 0.0015 + 0.003 * j, 0.0015 + 0.003 * k), r, density, 1.0);
        p.bodies.velocity.back() = Vec3(random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3));
        p.bodies.spin.back() = Vec3(random.uniform(-50, 50), random.uniform(-50, 50), random.uniform(-50, 50));
      }
  p.walls = box.walls;
  return Simulation(std::move(p), law(mu, mu_r), law(mu, mu_r), settings(5e-8, 9.81));
}
} // namespace

TEST(EnergyBalance, FrictionlessUndampedSystemConservesTotalEnergy)
{
  Simulation sim = gas_in_a_box(0.0, 0.0);
  sim.step();
  const double e0 = sim.energy().total();
  double worst = 0.0;
  int collisions_seen = 0;
  for (int n = 0; n < 20000; ++n)
  {
    sim.run(5);
    worst = std::max(worst, std::abs(sim.energy().total() - e0) / e0);
    collisions_seen += sim.contact_statistics().particle_contacts > 0;
  }
  EXPECT_GT(collisions_seen, 2000); // the test means something only if things collide
  EXPECT_LT(worst, 5e-3);
}

TEST(EnergyBalance, FrictionAndRollingResistanceOnlyDissipate)
{
  Simulation sim = gas_in_a_box(0.3, 0.25);
  sim.step();
  const double e0 = sim.energy().total();
  double highest = e0;
  for (int n = 0; n < 200; ++n)
  {
    sim.run(500);
    highest = std::max(highest, sim.energy().total());
  }
  EXPECT_LT(highest, e0 * 1.005);                 // no energy from nowhere
  EXPECT_LT(sim.energy().total(), e0 * 0.999);    // and some is dissipated by sliding
}

TEST(NeighbourList, FindsExactlyThePairsWithinReachAndKeepsHistory)
{
  SpecimenSpec spec;
  spec.upper = Vec3(0.025, 0.025, 0.025);
  spec.porosity = 0.6;
  SimulationState p = generate_specimen(spec, density, 1.0, 1.0);
  std::vector<Vec3>& x = p.bodies.position;
  const std::vector<double>& radius = p.spheres.radius;
  ASSERT_GT(x.size(), 2048u); // large enough for the threaded path
  ThreadPool pool(2);
  NeighbourList list;
  ContactStore store;
  const double skin = 1e-4;
  list.build(x, radius, {}, skin, 0.0, pool, store);
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected, found;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() < radius[i] + radius[j] + skin)
        expected.insert({i, j});
  const ContactTable& pairs = store.pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t q = pairs.begin[i]; q < pairs.begin[i + 1]; ++q)
      found.insert({i, pairs.other[q]});
  EXPECT_EQ(found, expected);
  // Incoming lists are the transpose of the pair list.
  std::size_t incoming = 0;
  for (std::uint32_t k = 0; k < x.size(); ++k)
    for (std::uint32_t q = list.incoming_begin[k]; q < list.incoming_begin[k + 1]; ++q, ++incoming)
      ASSERT_EQ(pairs.other[list.incoming_pair[q]], k);
  EXPECT_EQ(incoming, expected.size());

  // History survives a rebuild for pairs that stay listed.
  for (std::size_t q = 0; q < store.pairs.history.size(); ++q)
    store.pairs.history[q].shear_force = Vec3(double(q), 0, 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> tagged;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t q = pairs.begin[i]; q < pairs.begin[i + 1]; ++q)
      tagged[{i, pairs.other[q]}] = double(q);
  SeededRandom random(3);
  for (Vec3& xi : x)
    xi += Vec3(random.uniform(-2e-5, 2e-5), random.uniform(-2e-5, 2e-5), random.uniform(-2e-5, 2e-5));
  list.build(x, radius, {}, skin, 0.0, pool, store);
  int carried = 0;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t q = pairs.begin[i]; q < pairs.begin[i + 1]; ++q)
    {
      auto it = tagged.find({i, pairs.other[q]});
      const double want = it == tagged.end() ? 0.0 : it->second;
      ASSERT_EQ(pairs.history[q].shear_force.x(), want);
      carried += it != tagged.end();
    }
  EXPECT_GT(carried, 1000);
  // Some tagged pairs moved out of reach: the build says it dropped state.
  EXPECT_GT(list.dropped_with_state(), 0u);
}

TEST(NeighbourList, AsksForARebuildOnlyWhenAContactCouldBeMissed)
{
  SimulationState p;
  p.add_sphere(Vec3(0, 0, 0), 1e-3, density, 1.0);
  ThreadPool pool(1);
  NeighbourList list;
  std::vector<Wall> walls{floor_wall()};
  list.build(p.bodies.position, p.spheres.radius, walls, 2e-4, 0.0, pool, p.contacts);
  EXPECT_FALSE(list.needs_rebuild(0.9e-4, walls));
  EXPECT_TRUE(list.needs_rebuild(1.0e-4, walls));
  walls[0].origin.z() += 1.5e-4; // a wall moving towards the particle
  EXPECT_TRUE(list.needs_rebuild(0.6e-4, walls));
}
