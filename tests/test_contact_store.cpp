// The simulation state's contact store and its one reorder path: history is cleared whenever a
// pair is found apart, whatever the neighbour-list schedule; the schedule changes no result (to
// the bit); permuting and removing bodies carries every contact's state with its spheres.
#include "engine_fixture.hpp"
#include "io/config.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "protocol/specimen_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

using namespace shearbox;
using namespace shearbox::testing;

namespace
{
constexpr double r = 1e-3;

/// Two spheres side by side along x, pressed together by `overlap`.
SimulationState pressed_pair(double overlap)
{
  SimulationState s;
  s.add_sphere(Vec3(0, 0, 0), r, density, 1.0);
  s.add_sphere(Vec3(2 * r - overlap, 0, 0), r, density, 1.0);
  return s;
}

/// The contact history of pair (first, second) by sphere id, or nullptr.
const ContactHistory* pair_history(const Simulation& sim, SphereId a, SphereId b)
{
  const ContactTable& t = sim.state().contacts.pairs;
  const auto index = sim.state().sphere_index_by_id();
  std::uint32_t i = index[a], j = index[b];
  if (i > j)
    std::swap(i, j);
  for (std::uint32_t e = t.begin[i]; e < t.begin[i + 1]; ++e)
    if (t.other[e] == j)
      return &t.history[e];
  return nullptr;
}

Parameters demo_parameters(std::int64_t rebuild_interval)
{
  Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
  p.set("test.shear_displacement", 0.002);
  p.set("test.snapshot_displacements", std::vector<double>{0.0, 0.001, 0.002});
  p.set("solver.threads", std::int64_t(1));
  p.set("solver.neighbour_rebuild_interval", rebuild_interval);
  return p;
}
} // namespace

TEST(ContactStore, HistoryIsClearedWhenAPairIsFoundApartOnARebuildStep)
{
  // Shear a pressed pair until the spring holds a force, pull it apart on a step that rebuilds
  // the lists, then let it touch again: the new contact must start without shear force.
  Simulation sim(pressed_pair(2e-6), law(0.5, 0.0), law(0.0, 0.0), settings(1e-8));
  sim.bodies().velocity[1] = Vec3(0, 1e-3, 0);
  sim.run(200);
  const ContactHistory* loaded = pair_history(sim, 0, 1);
  ASSERT_NE(loaded, nullptr);
  ASSERT_GT(loaded->shear_force.norm(), 0.0);
  sim.calm();
  sim.bodies().position[1].x() += 5e-6; // 3 micrometres apart
  sim.invalidate_neighbours();
  sim.step(); // the rebuild step finds the pair apart
  sim.calm();
  sim.bodies().position[1].x() -= 5e-6 + 1e-9;
  sim.step(); // touching again, at rest: the shear spring has nothing to stretch
  const ContactHistory* again = pair_history(sim, 0, 1);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(sim.contact_statistics().particle_contacts, 1);
  EXPECT_EQ(again->shear_force.norm(), 0.0) << again->shear_force.transpose();
}

TEST(ContactStore, RebuildingTheListsEveryStepChangesNoResult)
{
  // The quick test box sheared 2 mm, once with the lists rebuilt when a contact could be missed and
  // once at every step: curves and snapshots equal to the bit.
  DirectShearProtocol scheduled(demo_parameters(0));
  DirectShearProtocol every_step(demo_parameters(1));
  const RunResult a = scheduled.run();
  const RunResult b = every_step.run();
  ASSERT_EQ(a.info.status, "complete");
  EXPECT_GT(every_step.simulation().neighbours().build_count(),
            5 * scheduled.simulation().neighbours().build_count());
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k)
    for (std::size_t c = 0; c < curve_columns().size(); ++c)
      ASSERT_EQ(curve_column(a.curve[k], c), curve_column(b.curve[k], c))
        << curve_columns()[c].name << " at point " << k;
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k)
  {
    EXPECT_EQ(a.snapshots[k].position, b.snapshots[k].position);
    EXPECT_EQ(a.snapshots[k].shear_force, b.snapshots[k].shear_force);
    EXPECT_EQ(a.snapshots[k].contact_pair, b.snapshots[k].contact_pair);
  }
  EXPECT_EQ(scheduled.simulation().neighbours().dropped_with_state(), 0u);
  EXPECT_EQ(every_step.simulation().neighbours().dropped_with_state(), 0u);
}

namespace
{
/// The quick test box's packing of x3 grains (about 180), sheared a little so the contacts carry
/// shear force and rolling moment.
DirectShearProtocol sheared_packing()
{
  Parameters p = demo_parameters(0);
  p.set("test.shear_displacement", 0.0002);
  p.set("test.snapshot_displacements", std::vector<double>{0.0});
  DirectShearProtocol test(p);
  test.run();
  return test;
}

/// Per sphere id: position; per (id, id) pair: shear force on the lower id.
struct ByIds
{
  std::map<SphereId, Vec3> position;
  std::map<std::pair<SphereId, SphereId>, Vec3> shear_force;
};

ByIds by_ids(const Simulation& sim)
{
  ByIds out;
  const SimulationState& s = sim.state();
  for (std::size_t i = 0; i < s.spheres.size(); ++i)
    out.position[s.spheres.id[i]] = s.bodies.position[s.spheres.body[i]];
  const ContactTable& t = s.contacts.pairs;
  for (std::uint32_t i = 0; i + 1 < t.begin.size(); ++i)
    for (std::uint32_t e = t.begin[i]; e < t.begin[i + 1]; ++e)
      if (t.touching[e])
      {
        SphereId a = s.spheres.id[i], b = s.spheres.id[t.other[e]];
        const Vec3 f = a < b ? t.history[e].shear_force : Vec3(-t.history[e].shear_force);
        out.shear_force[{std::min(a, b), std::max(a, b)}] = f;
      }
  return out;
}
} // namespace

TEST(StateReorder, PermutedBodiesCarryTheirContactsAndRunTheSamePhysics)
{
  DirectShearProtocol original = sheared_packing();
  DirectShearProtocol permuted = sheared_packing();
  Simulation& a = original.simulation();
  Simulation& b = permuted.simulation();
  const std::size_t n = b.bodies().size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  SeededRandom random(11);
  for (std::size_t k = n - 1; k > 0; --k)
    std::swap(order[k], order[std::size_t(random.uniform() * double(k + 1))]);

  const ByIds before = by_ids(b);
  ASSERT_GT(before.shear_force.size(), 150u);
  b.reorder(order);
  const ByIds after = by_ids(b);
  EXPECT_EQ(after.position, before.position); // moved with their ids, unchanged
  EXPECT_EQ(after.shear_force, before.shear_force); // roles swapped where the order flipped

  // The same steps: equal to round-off (sums run in another order), not to the bit. The
  // difference starts at 1e-18 m and grows about fivefold per 100 steps, until a contact opens
  // a step earlier in one run than in the other (seen after ~700 steps, a jump to 1e-10 m).
  for (int k = 0; k < 5; ++k)
  {
    original.advance(100, true);
    permuted.advance(100, true);
  }
  const ByIds x = by_ids(a), y = by_ids(b);
  double worst = 0.0;
  for (const auto& [id, position] : x.position)
    worst = std::max(worst, (position - y.position.at(id)).norm());
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(worst, 0.0); // another summation order does change the last bits
  EXPECT_NEAR(original.cap_stress(), permuted.cap_stress(), 1e-6 * original.cap_stress());
}

TEST(StateReorder, RemovedBodiesTakeTheirContactsAndOthersKeepTheirs)
{
  DirectShearProtocol test = sheared_packing();
  Simulation& sim = test.simulation();
  const ByIds before = by_ids(sim);
  // Remove every body whose sphere id is a multiple of 7.
  const std::vector<SphereId> ids = sim.spheres().id;
  std::vector<std::uint32_t> keep;
  for (std::uint32_t b = 0; b < ids.size(); ++b)
    if (ids[b] % 7 != 0)
      keep.push_back(b);
  sim.reorder(keep);
  const ByIds after = by_ids(sim);
  EXPECT_EQ(sim.bodies().size(), keep.size());
  EXPECT_EQ(sim.state().next_sphere_id, ids.size()); // ids are never reused
  std::size_t kept = 0;
  for (const auto& [key, force] : before.shear_force)
  {
    const bool gone = key.first % 7 == 0 || key.second % 7 == 0;
    if (gone)
      EXPECT_EQ(after.shear_force.count(key), 0u);
    else
    {
      ASSERT_EQ(after.shear_force.count(key), 1u);
      EXPECT_EQ(after.shear_force.at(key), force);
      ++kept;
    }
  }
  EXPECT_GT(kept, 80u);
  EXPECT_NO_THROW(test.advance(200, true));
}

TEST(ContactStore, ATableRefusesAContactListedTwice)
{
  std::vector<ContactEntry> entries{{0, 1, {}, true}, {0, 2, {}, true}, {0, 1, {}, false}};
  EXPECT_THROW(ContactTable::from_entries(3, entries), std::invalid_argument);
  entries.pop_back();
  const ContactTable t = ContactTable::from_entries(3, entries);
  EXPECT_EQ(t.begin, (std::vector<std::uint32_t>{0, 2, 2, 2}));
  EXPECT_EQ(t.touching_count(), 2u);
}
