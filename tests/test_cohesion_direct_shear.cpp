// Capillary cohesion switched on in a direct shear test of x3 grains at 40 kPa: the same dry-packed
// specimen (the generation law has no cohesion) is stronger when wet, by about what bridges of
// reduced pressure P* = d^2 sigma_n / F0 ~ 3 give, and the grains hold bridges across gaps.
#include "measure/curve_summary.hpp"
#include "protocol/direct_shear_protocol.hpp"

#include <gtest/gtest.h>

#include <iostream>

using namespace shearbox;

namespace
{
struct Sheared
{
  CurveSummary summary;
  std::int64_t bridges_across_gap = 0;
};

Sheared shear_x3_at_40kPa(double surface_tension)
{
  Parameters p;
  p.set("specimen.scale", 3.0);
  p.set("test.normal_stress", 40e3);
  p.set("test.shear_velocity", 0.05);
  p.set("test.shear_displacement", 0.0015);
  p.set("test.snapshot_displacements", std::vector<double>{});
  p.set("material.wall_rolling_friction", 0.0);
  p.set("solver.threads", std::int64_t(1));
  if (surface_tension > 0.0)
  {
    p.set("contact.cohesion", std::string("capillary"));
    p.set("material.surface_tension", surface_tension);
    p.set("material.bridge_volume_ratio", 0.05);
  }
  DirectShearProtocol test(p);
  Sheared out;
  const RunResult result = test.run();
  out.summary = summarize_curve(result.curve);
  out.bridges_across_gap = test.simulation().contact_statistics().bridges_across_gap;
  return out;
}
} // namespace

TEST(CohesionDirectShear, WetSpecimenIsStrongerAtLowStressAndHoldsBridgesAcrossGaps)
{
  // x3 grains: d ~ 5 mm, R ~ 2.5 mm; gamma = 20 N/m gives F0 = 2 pi R gamma ~ 0.3 N against
  // d^2 sigma_n ~ 1 N: P* ~ 3, where Badetti et al. (2018) see a clear cohesion.
  const Sheared dry = shear_x3_at_40kPa(0.0);
  const Sheared wet = shear_x3_at_40kPa(20.0);
  std::cout << "peak tau: dry " << dry.summary.peak_shear_stress * 1e-3 << " kPa, wet "
            << wet.summary.peak_shear_stress * 1e-3 << " kPa; bridges across gaps "
            << wet.bridges_across_gap << "\n";
  EXPECT_EQ(dry.bridges_across_gap, 0);
  EXPECT_GT(wet.bridges_across_gap, 10);
  // The servo still holds the applied stress.
  EXPECT_NEAR(wet.summary.mean_normal_stress, 40e3, 0.01 * 40e3);
  // Stronger by several kPa, yet still a sand (tau/sigma_n below 2).
  EXPECT_GT(wet.summary.peak_shear_stress, dry.summary.peak_shear_stress + 4e3);
  EXPECT_LT(wet.summary.peak_stress_ratio, 2.0);
}
