// Switching grain shape on moves a direct shear curve the way the literature says it should:
// elongated grains interlock and cannot roll away as easily as spheres, so the mobilised strength
// and the dilation rise (CEGEO 2012; Estrada et al. 2011 find rolling resistance standing in for
// angularity for the same reason). The quick test box with x2 grains at 160 kPa, 2 mm of shear,
// the same seed with spheres and with two-sphere clumps of aspect ratio 1.5 (same volumes).
#include "io/config.hpp"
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
  double mobilised = 0.0; ///< mean tau/sigma_n from 1 to 2 mm
  double porosity = 0.0;  ///< at the start of shear
  double final_dilation = 0.0; ///< m
};

Sheared shear(const std::string& shape)
{
  Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
  p.set("specimen.scale", 2.0);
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

TEST(ClumpDirectShear, ElongatedGrainsAreStrongerAndDilateMoreThanSpheresOfTheSameVolume)
{
  const Sheared spheres = shear("sphere");
  const Sheared clumps = shear("clump");
  std::cout << "mobilised tau/sigma_n 1-2 mm: spheres " << spheres.mobilised << " (n0 " << spheres.porosity
            << "), clumps " << clumps.mobilised << " (n0 " << clumps.porosity << "); final dilation "
            << spheres.final_dilation * 1e3 << " and " << clumps.final_dilation * 1e3 << " mm\n";
  // Three seeds measured: +0.12 to +0.16 (spheres 1.08-1.16, clumps 1.19-1.31).
  EXPECT_GT(clumps.mobilised, spheres.mobilised + 0.06);
  EXPECT_GT(clumps.final_dilation, spheres.final_dilation);
  // Clumps of the same volume pack denser in this box (0.40 against 0.44).
  EXPECT_LT(clumps.porosity, spheres.porosity);
  // Still a sand, and the servo still holds the stress.
  EXPECT_LT(clumps.summary.peak_stress_ratio, 2.0);
  EXPECT_NEAR(clumps.summary.mean_normal_stress, 160e3, 0.01 * 160e3);
}
