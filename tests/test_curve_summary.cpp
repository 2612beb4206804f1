// The features a curve is summarized by, on curves whose answers are known: a peak, a residual
// plateau, the deepest contraction and the steepest dilation of a made-up test.
#include "measure/curve_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace shearbox;

namespace
{
/// A made-up 8 mm test at sigma_n = 100 kPa: tau rises to 80 kPa at 2 mm and falls to a 60 kPa
/// plateau from 4 mm; the cap sinks 0.05 mm by 1 mm, then rises at dv/du = 0.25 from 2 to 4 mm
/// and stays level.
std::vector<CurvePoint> made_up_test()
{
  std::vector<CurvePoint> curve;
  CurvePoint consolidation;
  consolidation.stage = 2;
  consolidation.shear_stress = 1e6; // not a shear point: must not count
  consolidation.porosity = 0.5;
  curve.push_back(consolidation);
  for (int k = 0; k <= 400; ++k)
  {
    CurvePoint c;
    c.stage = 3;
    const double u = 8e-3 * k / 400.0;
    c.shear_displacement = u;
    c.normal_stress = 100e3;
    c.porosity = 0.42 + 1e-5 * k; // the specimen loosens as it dilates
    c.shear_stress = u < 2e-3 ? 80e3 * u / 2e-3 : (u < 4e-3 ? 80e3 - 20e3 * (u - 2e-3) / 2e-3 : 60e3);
    if (u < 1e-3)
      c.vertical_displacement = -0.05e-3 * u / 1e-3;
    else if (u < 2e-3)
      c.vertical_displacement = -0.05e-3;
    else if (u < 4e-3)
      c.vertical_displacement = -0.05e-3 + 0.25 * (u - 2e-3);
    else
      c.vertical_displacement = -0.05e-3 + 0.25 * 2e-3;
    curve.push_back(c);
  }
  return curve;
}
} // namespace

TEST(CurveSummary, FindsPeakResidualContractionAndTheSteepestDilation)
{
  const CurveSummary s = summarize_curve(made_up_test());
  ASSERT_TRUE(s.has_shear);
  EXPECT_DOUBLE_EQ(s.initial_porosity, 0.42);
  EXPECT_DOUBLE_EQ(s.peak_shear_stress, 80e3);
  EXPECT_NEAR(s.peak_displacement, 2e-3, 1e-12);
  EXPECT_DOUBLE_EQ(s.peak_stress_ratio, 0.8);
  EXPECT_NEAR(s.residual_shear_stress, 60e3, 1e-6);
  EXPECT_NEAR(s.max_contraction, 0.05e-3, 1e-12);
  EXPECT_NEAR(s.max_dilation, 0.45e-3, 1e-12);
  EXPECT_NEAR(s.final_vertical_displacement, 0.45e-3, 1e-12);
  // A window of 0.8 mm fits inside the 2 mm of steady rise: the slope there, in the middle of it.
  EXPECT_NEAR(s.max_dilation_rate, 0.25, 1e-9);
  EXPECT_GT(s.max_dilation_rate_displacement, 2e-3 + 0.4e-3 - 1e-9);
  EXPECT_LT(s.max_dilation_rate_displacement, 4e-3 - 0.4e-3 + 1e-9);
}

TEST(CurveSummary, ASpecimenThatOnlyContractsHasANegativeDilationRate)
{
  std::vector<CurvePoint> curve;
  for (int k = 0; k <= 100; ++k)
  {
    CurvePoint c;
    c.stage = 3;
    c.shear_displacement = 1e-3 * k / 100.0;
    c.normal_stress = 40e3;
    c.vertical_displacement = -0.1 * c.shear_displacement;
    curve.push_back(c);
  }
  const CurveSummary s = summarize_curve(curve);
  EXPECT_NEAR(s.max_dilation_rate, -0.1, 1e-9);
  EXPECT_EQ(s.max_dilation, 0.0);
}
