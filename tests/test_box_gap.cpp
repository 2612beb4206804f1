// The gap between the box halves (box.gap): the upper box is lifted by the gap before shearing,
// grains that leave the box through it are removed and counted exactly (every lost grain counted,
// its volume taken out of the porosity), a gap narrower than the smallest grain loses none, and an
// opening of about a grain weakens the specimen and lowers its dilation.
#include "measure/curve_summary.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "state/spheres.hpp"

#include <gtest/gtest.h>

#include <iostream>

using namespace shearbox;

namespace
{
/// A 30 x 30 x 24 mm box of x3 grains (D 3.6-6.45 mm, about 180), sheared 1 mm at 160 kPa.
Parameters small_box_with_gap(double gap)
{
  Parameters p;
  p.set("box.length", 0.03);
  p.set("box.width", 0.03);
  p.set("specimen.scale", 3.0);
  p.set("specimen.growth_steps", std::int64_t(2000));
  p.set("test.normal_stress", 160e3);
  p.set("test.shear_velocity", 0.05);
  p.set("test.shear_displacement", 0.001);
  p.set("test.snapshot_displacements", std::vector<double>{0.0, 0.001});
  p.set("box.gap", gap);
  p.set("solver.threads", std::int64_t(1));
  return p;
}
} // namespace

TEST(BoxGap, GrainsThatLeaveThroughAWideGapAreRemovedAndCountedExactly)
{
  // Wider than the largest grain (1.5 of them): grains at the level of the opening flow out under
  // the load (at 8 mm they still arch across it).
  DirectShearProtocol test(small_box_with_gap(0.010));
  test.generate();
  test.equilibrate();
  test.consolidate();
  const std::size_t before = test.simulation().bodies().size();
  const double volume_before = test.result().info.solid_volume;
  const double upper_wall_z = test.simulation().walls()[6].origin.z();
  ASSERT_EQ(test.simulation().walls()[6].name, "upper_left");
  const RunResult result = test.run();
  ASSERT_EQ(result.info.status, "complete");
  const std::size_t after = test.simulation().bodies().size();
  const std::int64_t escaped = test.progress().escaped_grains;
  EXPECT_GT(escaped, 0);
  EXPECT_EQ(std::int64_t(before - after), escaped);
  EXPECT_EQ(result.curve.back().escaped_grains, escaped);
  // The upper box stands the gap higher; the lower box has sheared 1 mm.
  EXPECT_NEAR(test.simulation().walls()[6].origin.z() - upper_wall_z, 0.010, 1e-12);
  EXPECT_NEAR(result.curve.back().shear_displacement, 0.001, 1e-6);
  // The solid volume left is that of the grains left: the porosity counts only them.
  double volume = 0.0;
  for (double r : test.simulation().spheres().radius)
    volume += sphere_volume(r);
  EXPECT_NEAR(result.info.solid_volume, volume, 1e-12 * volume);
  EXPECT_NEAR(volume + test.progress().escaped_volume, volume_before, 1e-12 * volume_before);
  // Every grain still there is inside the footprint of the two halves.
  const double shift = test.simulation().walls()[0].origin.x();
  for (std::size_t i = 0; i < after; ++i)
  {
    const Vec3& x = test.simulation().bodies().position[i];
    const double r = test.simulation().spheres().radius[i];
    EXPECT_GE(x.x(), std::min(0.0, shift) - r);
    EXPECT_LE(x.x(), 0.03 + std::max(0.0, shift) + r);
    EXPECT_GE(x.y(), -r);
    EXPECT_LE(x.y(), 0.03 + r);
  }
}

TEST(BoxGap, AGapNarrowerThanTheSmallestGrainLosesNone)
{
  DirectShearProtocol test(small_box_with_gap(0.003)); // smallest grain 3.6 mm
  const std::size_t before = test.simulation().bodies().size();
  const RunResult result = test.run();
  ASSERT_EQ(result.info.status, "complete");
  EXPECT_EQ(test.progress().escaped_grains, 0);
  EXPECT_EQ(test.simulation().bodies().size(), before);
  EXPECT_NEAR(test.progress().gap_opened, 0.003, 0.0);
}

TEST(BoxGap, AnOpeningOfAboutOneGrainLowersTheStrengthAndTheDilation)
{
  // The full box of x3 grains at 40 kPa, 2 mm of shear: lifting the upper box by about the mean
  // grain size frees the shear zone from the walls at the shear plane, and the specimen is weaker
  // and dilates less (Kim, Shibuya et al. 2012: a wider opening lowers strength and dilatancy).
  // Seeds move these by some 5 %; the gap by 25 % and more.
  auto sheared = [](double gap)
  {
    Parameters p;
    p.set("specimen.scale", 3.0);
    p.set("test.normal_stress", 40e3);
    p.set("test.shear_velocity", 0.05);
    p.set("test.shear_displacement", 0.002);
    p.set("test.snapshot_displacements", std::vector<double>{});
    p.set("box.gap", gap);
    p.set("solver.threads", std::int64_t(1));
    DirectShearProtocol test(p);
    return summarize_curve(test.run().curve);
  };
  const CurveSummary closed = sheared(0.0);
  const CurveSummary open = sheared(0.005);
  std::cout << "tau at 2 mm " << closed.peak_shear_stress * 1e-3 << " -> " << open.peak_shear_stress * 1e-3
            << " kPa, dilation " << closed.max_dilation * 1e3 << " -> " << open.max_dilation * 1e3 << " mm\n";
  EXPECT_LT(open.peak_shear_stress, 0.85 * closed.peak_shear_stress);
  EXPECT_LT(open.max_dilation, 0.75 * closed.max_dilation);
  EXPECT_GT(open.max_dilation, 0.0); // a dense sand still dilates
  EXPECT_NEAR(open.mean_normal_stress, 40e3, 0.01 * 40e3);
}

namespace
{
/// Runs the test, following the floating upper frame: its lowest lift during shear and its lift
/// and the cap's height when half the shear is done.
struct FrameTrack
{
  double lowest_lift = 1e9;
  double lift_at_half = -1.0;
  double cap_at_half = -1.0;
};
FrameTrack run_following_the_frame(DirectShearProtocol& test)
{
  FrameTrack track;
  test.set_chunk_callback(
    [&](const DirectShearProtocol& t)
    {
      if (!t.shearing())
        return;
      track.lowest_lift = std::min(track.lowest_lift, t.progress().upper_box_lift);
      if (track.lift_at_half < 0 &&
          t.shear_displacement() >= 0.5 * t.result().parameters.real("test.shear_displacement"))
      {
        track.lift_at_half = t.progress().upper_box_lift;
        track.cap_at_half = t.simulation().walls()[t.box().cap].origin.z();
      }
    });
  EXPECT_EQ(test.run().info.status, "complete");
  return track;
}
} // namespace

TEST(BoxGap, AFloatingUpperBoxTooHeavyForTheSandComesDownOntoTheLowerOne)
{
  // 100 kg (981 N, against 144 N of normal load) on smooth walls: nothing can carry it, and it
  // falls the 1 mm in about 14 ms (1 mm of shear takes 20 ms).
  Parameters p = small_box_with_gap(0.001);
  p.set("box.upper_box_mass", 100.0);
  DirectShearProtocol test(p);
  const double z_before = test.simulation().walls()[6].origin.z();
  run_following_the_frame(test);
  EXPECT_EQ(test.progress().upper_box_lift, 0.0);
  EXPECT_NEAR(test.simulation().walls()[6].origin.z(), z_before, 1e-12); // back on the lower frame
}

TEST(BoxGap, AFloatingUpperBoxRidesOnTheSandThroughTheWallFriction)
{
  // 0.5 kg on walls of friction 0.5: the grains carry it, and it rises with the dilating sand.
  Parameters p = small_box_with_gap(0.002);
  p.set("box.upper_box_mass", 0.5);
  p.set("material.wall_friction", 0.5);
  DirectShearProtocol test(p);
  const FrameTrack track = run_following_the_frame(test);
  EXPECT_GT(track.lowest_lift, 0.001);
  const double cap_rise = test.simulation().walls()[test.box().cap].origin.z() - track.cap_at_half;
  const double frame_rise = test.progress().upper_box_lift - track.lift_at_half;
  ASSERT_GT(cap_rise, 0.0) << "the specimen should dilate in the second half";
  EXPECT_GT(frame_rise, 0.0);
  EXPECT_LT(frame_rise, 2.0 * cap_rise);
  // Held where the gap screws set it (mass 0), it stays at the gap.
  p.set("box.upper_box_mass", 0.0);
  DirectShearProtocol held(p);
  run_following_the_frame(held);
  EXPECT_EQ(held.progress().upper_box_lift, 0.002);
}
