// The protocol runs at the same physical pace at any time step: radius expansion, the holds, the
// step limits and the cap servo count steps of the reference step (0.5 x the undamped critical
// step), so a law that only lowers the step (a dashpot) or another safety factor grows and presses
// the same specimen, up to the chaos of a changed trajectory. Counted in plain steps, the grains
// grew four times faster at a quarter of the step and packed looser (x3 grains, 160 kPa: porosity
// 0.474 at a sixth of the step against 0.443).
#include "io/parameters.hpp"
#include "packing_box.hpp"
#include "protocol/direct_shear_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

using namespace shearbox;

namespace
{
/// The time-step tests' packing box at `safety` times the critical step; `p` may choose the
/// contact laws.
Parameters pace_box(double safety, Parameters p = {})
{
  p.set("solver.safety_factor", safety);
  return shearbox::testing::packing_box_160kPa(std::move(p));
}

struct Prepared
{
  double pace = 0.0;
  double growth_time = 0.0; ///< s of simulated time the generation took
  std::int64_t growth_steps = 0;
  double porosity = 0.0;    ///< after consolidation
};

Prepared prepare(const Parameters& p)
{
  DirectShearProtocol test(p);
  test.generate();
  Prepared out;
  out.pace = test.progress().protocol_pace;
  out.growth_time = test.simulation().time();
  out.growth_steps = test.simulation().step_count();
  test.equilibrate();
  test.consolidate();
  out.porosity = test.porosity();
  return out;
}
} // namespace

TEST(ProtocolPace, AtTheReferenceStepThePaceIsOne)
{
  DirectShearProtocol test(pace_box(0.5));
  EXPECT_EQ(test.progress().protocol_pace, 1.0); // exactly: 0.5 runs step for step as before the pace
}

TEST(ProtocolPace, AtTheDefaultStepThePaceIsTwoThirds)
{
  // The default 0.75 keeps the physical pace the counts were chosen with at 0.5.
  DirectShearProtocol test(shearbox::testing::packing_box_160kPa());
  EXPECT_EQ(Parameters().real("solver.safety_factor"), 0.75);
  EXPECT_NEAR(test.progress().protocol_pace, 0.5 / 0.75, 1e-12);
}

TEST(ProtocolPace, AtAQuarterOfTheStepTheSpecimenGrowsAsLongAndPacksAlike)
{
  const Prepared reference = prepare(pace_box(0.5));
  const Prepared fine = prepare(pace_box(0.125));
  EXPECT_NEAR(fine.pace, 4.0, 1e-12);
  EXPECT_EQ(fine.growth_steps, 4 * reference.growth_steps);
  EXPECT_NEAR(fine.growth_time, reference.growth_time, 1e-3 * reference.growth_time);
  // The porosities of three seeds at 0.5 spread by about 0.004 in this box.
  EXPECT_NEAR(fine.porosity, reference.porosity, 0.006)
    << "porosity " << fine.porosity << " at 0.125 against " << reference.porosity << " at 0.5";
}

TEST(ProtocolPace, FullRollingDampingRunsAtItsOwnStepAndTheReferencePace)
{
  // The rolling dashpot at eta_r = 1 lowers the step to 0.34 of the undamped one; the pace makes
  // up for it.
  Parameters damped;
  damped.set("contact.rolling", std::string("linear_damped"));
  damped.set("material.rolling_damping", 1.0);
  const Prepared reference = prepare(pace_box(0.5));
  const Prepared with_dashpot = prepare(pace_box(0.5, damped));
  EXPECT_NEAR(with_dashpot.pace, 1.0 / (std::sqrt(1.0 + 7.0 / 4.0) - std::sqrt(7.0 / 4.0)), 1e-9);
  // The growth runs in chunks of ten steps: it may end up to ten steps late.
  EXPECT_NEAR(with_dashpot.growth_time, reference.growth_time, 5e-3 * reference.growth_time);
  EXPECT_NEAR(with_dashpot.porosity, reference.porosity, 0.006);
}
