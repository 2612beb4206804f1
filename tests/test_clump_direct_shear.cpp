// Switching grain shape on moves a direct shear curve the way the literature says it should:
// elongated grains fill space better and cannot roll away as easily as spheres, so a specimen of
// clumps packs denser and dilates more (CEGEO 2012; Estrada et al. 2011 find rolling resistance
// standing in for angularity for the same reason). The quick test box with x2 grains at 160 kPa,
// 2 mm of shear, the same seeds with spheres and with two-sphere clumps of aspect ratio 1.5 (same
// volumes). Their higher strength is measured where it stands out of the scatter (x3, 5 mm at
// 0.01 m/s, three seeds: docs/effects.md, "Signature"); in this box it does not: twelve pairs
// (seeds 1-6 at steps 0.5 and 0.75) gave +0.07 +- 0.14 in tau/sigma_n over 1-2 mm, one pair in
// three weaker, while the clumps packed denser in all twelve and dilated more in eleven.
#include "io/config.hpp"
#include "measure/curve_summary.hpp"
#include "protocol/direct_shear_protocol.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>

using namespace shearbox;

namespace
{
struct Sheared
{
  CurveSummary summary;
  double mobilised = 0.0; ///< mean tau/sigma_n from 1 to 2 mm
  double porosity = 0.0;  ///< at the start of shear
  double final_dilation = 0.0; ///< m
};

Sheared shear(const std::string& shape, std::int64_t seed)
{
  Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
  p.set("specimen.scale", 2.0);
  p.set("specimen.seed", seed);
  p.set("specimen.grain_shape", shape);
  p.set("specimen.clump_aspect_ratio", 1.5);
  p.set("test.shear_displacement", 0.002);
  p.set("test.snapshot_displacements", std::vector<double>{0.0});
  p.set("solver.threads", std::int64_t(1));
  DirectShearProtocol test(p);
  const RunResult result = test.run();
  EXPECT_EQ(result.info.status, "complete");
  Sheared out;
  out.summary = summarize_curve(result.curve);
  double sum = 0.0;
  int n = 0;
  bool first = true;
  for (const CurvePoint& c : result.curve)
  {
    if (c.stage != int(Stage::Shear))
      continue;
    if (first)
      out.porosity = c.porosity;
    first = false;
    out.final_dilation = c.vertical_displacement;
    if (c.shear_displacement >= 1e-3)
    {
      sum += c.shear_stress / c.normal_stress;
      ++n;
    }
  }
  out.mobilised = n ? sum / n : 0.0;
  return out;
}
} // namespace

TEST(ClumpDirectShear, ElongatedGrainsPackDenserAndDilateMoreThanSpheresOfTheSameVolume)
{
  double sphere_dilation = 0.0, clump_dilation = 0.0;
  for (std::int64_t seed : {1, 2, 3})
  {
    const Sheared spheres = shear("sphere", seed);
    const Sheared clumps = shear("clump", seed);
    std::cout << "seed " << seed << ": mobilised tau/sigma_n 1-2 mm: spheres " << spheres.mobilised << " (n0 "
              << spheres.porosity << "), clumps " << clumps.mobilised << " (n0 " << clumps.porosity
              << "); final dilation " << spheres.final_dilation * 1e3 << " and " << clumps.final_dilation * 1e3
              << " mm\n";
    // 0.40 against 0.44 on every seed measured.
    EXPECT_LT(clumps.porosity, spheres.porosity - 0.02) << "seed " << seed;
    sphere_dilation += spheres.final_dilation / 3.0;
    clump_dilation += clumps.final_dilation / 3.0;
    // Still a sand, and the servo still holds the stress.
    EXPECT_LT(clumps.summary.peak_stress_ratio, 2.0);
    EXPECT_NEAR(clumps.summary.mean_normal_stress, 160e3, 0.01 * 160e3);
  }
  // Twelve pairs: +0.14 +- 0.12 mm per pair, so a mean of three is about two of its sd above zero.
  EXPECT_GT(clump_dilation, sphere_dilation + 0.03e-3);
}
