// The gap diagnosis' parts against what they must give: curve features read off curves of known
// shape (with and without reading noise), the fit recovering known parameters from a known
// signature and preferring the simpler candidate when both explain the gap, the signature's own
// uncertainty carried through the interpolation into the fit, the lab reader
// naming every problem of a bad lab folder, and the blind benchmark's answer key kept out of
// the diagnosis' reach.
#include "cli_process.hpp"
#include "gap/curve_features.hpp"
#include "gap/gap_candidates.hpp"
#include "gap/gap_diagnosis.hpp"
#include "gap/gap_fit.hpp"
#include "gap/gap_signature.hpp"
#include "gap/lab_dataset.hpp"
#include "io/config.hpp"
#include "io/curves_csv.hpp"
#include "study/case_record.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <variant>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox;
using namespace shearbox::test_support;

/// tau rises linearly to 100 kPa at 1 mm, falls to 80 kPa at 2 mm and stays; the cap sinks to
/// -0.05 mm at 0.5 mm, then rises at dv/du = 0.2 to the end (5 mm); sigma_n = 100 kPa.
ShearCurve known_curve(double tau_noise, double v_noise, unsigned seed)
{
  std::mt19937 random(seed);
  std::normal_distribution<double> tau_n(0.0, tau_noise), v_n(0.0, v_noise);
  ShearCurve c;
  c.normal_stress = 100e3;
  for (int k = 0; k <= 1000; ++k)
  {
    const double u = 5e-3 * k / 1000.0; // m
    const double mm = 1e3 * u;
    const double tau = mm <= 1 ? 100e3 * mm : mm <= 2 ? 100e3 - 20e3 * (mm - 1) : 80e3;
    const double v = mm <= 0.5 ? -0.1e-3 * mm : -0.05e-3 + 0.2 * (u - 0.5e-3);
    c.shear_displacement.push_back(u);
    c.shear_stress.push_back(tau + (k ? tau_n(random) : 0.0));
    c.vertical_displacement.push_back(v + (k ? v_n(random) : 0.0));
  }
  return c;
}

double feature(const FeatureValues& f, const std::string& name) { return f[feature_index(name)]; }

fs::path write(const fs::path& path, const std::string& text)
{
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

std::string lab_csv(double sigma_kpa, double u_factor = 1.0, double tau_factor = 1.0)
{
  std::string text = "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n";
  for (int k = 0; k <= 50; ++k)
    text += std::to_string(0.1 * k * u_factor) + "," + std::to_string(tau_factor * 0.8 * sigma_kpa * std::min(1.0, k / 10.0)) +
            "," + std::to_string(0.02 * k * u_factor) + "," + std::to_string(sigma_kpa * tau_factor) + "\n";
  return text;
}

std::string read_error(const fs::path& lab)
{
  try
  {
    (void)read_lab_dataset(lab);
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return "(no error)";
}
} // namespace

TEST(GapFeatures, AKnownCurveGivesItsFeatures)
{
  const FeatureValues f = curve_features(known_curve(0.0, 0.0, 1));
  // The smoothing window (0.2 mm, a local linear fit) is exact on straight stretches and rounds a
  // kink off within it: the peak's level and place, the bottom of the contraction.
  EXPECT_NEAR(feature(f, "peak_stress_ratio"), 1.0, 0.02);
  EXPECT_NEAR(feature(f, "peak_displacement"), 1.0, 0.1);
  EXPECT_NEAR(feature(f, "residual_stress_ratio"), 0.8, 1e-6);
  EXPECT_NEAR(feature(f, "softening"), 0.2, 0.02);
  EXPECT_NEAR(feature(f, "initial_stiffness"), 100.0, 3.0); // kPa/mm
  EXPECT_NEAR(feature(f, "max_contraction"), 0.05, 0.01);
  EXPECT_NEAR(feature(f, "dilation_rate"), 0.2, 1e-9);
  EXPECT_NEAR(feature(f, "final_vertical_displacement"), -0.05 + 0.2 * 4.5, 1e-9);
  // At 1 mm, the kink of the peak: the window's mean of 100 kPa + 100 kPa/mm x and - 20 kPa/mm x.
  EXPECT_NEAR(feature(f, "early_stress_ratio"), 0.97, 0.003);
  EXPECT_NEAR(feature(f, "late_dilation_rate"), 0.2, 1e-9);
}

TEST(GapFeatures, ReadingNoiseMovesTheFeaturesLessThanTheirResolution)
{
  const FeatureValues clean = curve_features(known_curve(0.0, 0.0, 1));
  for (unsigned seed = 1; seed <= 5; ++seed)
  {
    const FeatureValues noisy = curve_features(known_curve(1e3, 5e-6, seed)); // 1 kPa, 5 um
    EXPECT_NEAR(feature(noisy, "peak_stress_ratio"), feature(clean, "peak_stress_ratio"), 0.01);
    EXPECT_NEAR(feature(noisy, "residual_stress_ratio"), feature(clean, "residual_stress_ratio"), 0.005);
    EXPECT_NEAR(feature(noisy, "peak_displacement"), feature(clean, "peak_displacement"), 0.1);
    EXPECT_NEAR(feature(noisy, "dilation_rate"), feature(clean, "dilation_rate"), 0.01);
    EXPECT_NEAR(feature(noisy, "max_contraction"), feature(clean, "max_contraction"), 0.005);
    EXPECT_NEAR(feature(noisy, "early_stress_ratio"), feature(clean, "early_stress_ratio"), 0.005);
    EXPECT_NEAR(feature(noisy, "late_dilation_rate"), feature(clean, "late_dilation_rate"), 0.005);
  }
}

TEST(GapFeatures, AComparedRangeShorterThanTheCurveCutsIt)
{
  const FeatureValues f = curve_features(known_curve(0.0, 0.0, 1), 1.5e-3);
  EXPECT_NEAR(feature(f, "final_vertical_displacement"), -0.05 + 0.2 * 1.0, 0.01);
  EXPECT_NEAR(feature(f, "residual_stress_ratio"), 0.93, 0.01) << "the mean over 1.2-1.5 mm";
}

TEST(GapFeatures, ACoarselySampledCurveIsReadAsAPolylineNotAsSteps)
{
  const ShearCurve fine = known_curve(0.0, 0.0, 1);
  ShearCurve coarse = fine; // 21 readings, 0.25 mm apart: fewer than three in any smoothing window
  coarse.shear_displacement.clear();
  coarse.shear_stress.clear();
  coarse.vertical_displacement.clear();
  for (std::size_t k = 0; k < fine.shear_displacement.size(); k += 50)
  {
    coarse.shear_displacement.push_back(fine.shear_displacement[k]);
    coarse.shear_stress.push_back(fine.shear_stress[k]);
    coarse.vertical_displacement.push_back(fine.vertical_displacement[k]);
  }
  const FeatureValues a = curve_features(fine), b = curve_features(coarse);
  // Read as steps, the stiffness came out 25 % high: the readings alone made a gap.
  EXPECT_NEAR(feature(b, "initial_stiffness"), feature(a, "initial_stiffness"), 0.03 * feature(a, "initial_stiffness"));
  EXPECT_NEAR(feature(b, "peak_stress_ratio"), feature(a, "peak_stress_ratio"), 0.02);
  EXPECT_NEAR(feature(b, "residual_stress_ratio"), feature(a, "residual_stress_ratio"), 0.005);
  EXPECT_NEAR(feature(b, "dilation_rate"), feature(a, "dilation_rate"), 0.01);
  EXPECT_NEAR(feature(b, "final_vertical_displacement"), feature(a, "final_vertical_displacement"), 0.01);
  EXPECT_NEAR(feature(b, "max_contraction"), feature(a, "max_contraction"), 0.01);
}

TEST(GapFeatures, AnEnvelopePointGivesOnlyItsRatios)
{
  const FeatureValues f = envelope_point_features(40e3, 36e3, -1.0);
  EXPECT_DOUBLE_EQ(feature(f, "peak_stress_ratio"), 0.9);
  EXPECT_TRUE(std::isnan(feature(f, "residual_stress_ratio")));
  EXPECT_TRUE(std::isnan(feature(f, "dilation_rate")));
}

namespace
{
/// An axis whose probes change feature 1 by `slope` per unit at stress 0 and by `slope / 2` at
/// stress 1, feature 6 by `dilation` per unit; nothing else.
SignatureAxis linear_axis(const std::string& name, double slope, double dilation)
{
  SignatureAxis a;
  a.candidate = name;
  a.key = "material." + name;
  a.off = 0.0;
  a.lower = 0.0;
  a.upper = 2.0;
  for (double v : {0.0, 0.5, 1.0})
  {
    a.values.push_back(v);
    std::vector<FeatureValues> change(2, FeatureValues(feature_specs().size(), 0.0));
    change[0][1] = slope * v;
    change[1][1] = 0.5 * slope * v;
    change[0][6] = change[1][6] = dilation * v;
    a.change.push_back(change);
  }
  return a;
}

std::vector<Observation> observed(const SignatureAxis& a, double theta)
{
  std::vector<Observation> o;
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t k : {std::size_t(1), std::size_t(6)})
      o.push_back({s, k, 1.0 + a.at(theta, s)[k], 1.0, 0.01});
  return o;
}
} // namespace

TEST(GapFit, RecoversTheParameterThatMadeTheGap)
{
  const SignatureAxis a = linear_axis("a", 0.2, 0.1);
  for (double truth : {0.3, 0.8, 1.4}) // inside, at the probes' end, extrapolated beyond it
  {
    const CandidateFit fit = fit_candidate("a", {"a"}, {&a}, observed(a, truth));
    EXPECT_NEAR(fit.values[0], truth, 1e-3);
    EXPECT_LT(fit.chi2, 1e-6);
    EXPECT_NEAR(fit.sd[0], 0.01 / std::sqrt(0.04 + 0.01 + 0.02), 0.002) << "sd from the chi2 curvature";
  }
}

TEST(GapFit, TwoAxesAddTheirChangesAndBothAreRecovered)
{
  const SignatureAxis a = linear_axis("a", 0.2, 0.0), b = linear_axis("b", 0.0, 0.1);
  std::vector<Observation> o;
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t k : {std::size_t(1), std::size_t(6)})
      o.push_back({s, k, 1.0 + a.at(0.6, s)[k] + b.at(1.2, s)[k], 1.0, 0.01});
  const CandidateFit fit = fit_candidate("a+b", {"a", "b"}, {&a, &b}, o);
  EXPECT_NEAR(fit.values[0], 0.6, 2e-3);
  EXPECT_NEAR(fit.values[1], 1.2, 2e-3);
}

TEST(GapFit, TheInformationCriterionChargesForTheExtraParameter)
{
  const SignatureAxis a = linear_axis("a", 0.2, 0.1), b = linear_axis("b", 0.0, 0.1);
  const auto o = observed(a, 0.5);
  const CandidateFit one = fit_candidate("a", {"a"}, {&a}, o);
  const CandidateFit two = fit_candidate("a+b", {"a", "b"}, {&a, &b}, o);
  EXPECT_LE(two.chi2, one.chi2 + 1e-9);
  EXPECT_NEAR(two.bic - one.bic, std::log(double(o.size())), 1e-6) << "the pair gains nothing but pays ln n";
}

TEST(GapFit, TwoPointsOfAnAxisAtOneValueMakeNoSegmentOfZeroWidth)
{
  // A probe at the model's own value (a --model whose value is a probe's), at either end.
  for (const std::vector<double>& values : {std::vector<double>{0.0, 0.0, 0.5}, std::vector<double>{0.0, 0.5, 0.5}})
  {
    SignatureAxis a;
    a.candidate = "a";
    a.key = "material.a";
    a.lower = 0.0;
    a.upper = 2.0;
    for (double v : values)
    {
      a.values.push_back(v);
      a.change.emplace_back(1, FeatureValues(feature_specs().size(), 0.2 * v));
    }
    EXPECT_DOUBLE_EQ(a.at(0.0, 0)[1], 0.0);
    EXPECT_NEAR(a.at(0.25, 0)[1], 0.05, 1e-12);
    EXPECT_NEAR(a.at(1.0, 0)[1], 0.2, 1e-12) << "extrapolated from the last segment of some width";
  }
}

TEST(GapFit, AWrongCandidateLeavesTheGap)
{
  const SignatureAxis a = linear_axis("a", 0.2, 0.1), b = linear_axis("b", 0.0, -0.1);
  const auto o = observed(a, 1.0);
  const CandidateFit wrong = fit_candidate("b", {"b"}, {&b}, o);
  const double none = gap_chi2({}, {}, o);
  EXPECT_DOUBLE_EQ(wrong.values[0], 0.0) << "b can only make the dilation gap larger";
  EXPECT_NEAR(wrong.chi2, none, 1e-9);
}

namespace
{
/// linear_axis with every probe's change known to a variance `v` (the model's own value exactly).
SignatureAxis uncertain_axis(const std::string& name, double slope, double dilation, double v)
{
  SignatureAxis a = linear_axis(name, slope, dilation);
  for (double value : a.values)
    a.change_variance.emplace_back(2, FeatureValues(feature_specs().size(), value == a.off ? 0.0 : v));
  return a;
}
} // namespace

TEST(GapFit, TheSignaturesVarianceFollowsTheInterpolationWeights)
{
  const SignatureAxis a = uncertain_axis("a", 0.2, 0.1, 4e-4); // probes at 0.5 and 1 of 0..2
  EXPECT_DOUBLE_EQ(a.variance_at(0.0, 0)[1], 0.0) << "the model's own value is no probe";
  EXPECT_DOUBLE_EQ(a.variance_at(0.5, 0)[1], 4e-4);
  EXPECT_NEAR(a.variance_at(0.25, 1)[1], 0.25 * 4e-4, 1e-15) << "halfway to the first probe: weight 1/2";
  EXPECT_NEAR(a.variance_at(0.75, 0)[6], (0.25 + 0.25) * 4e-4, 1e-15) << "between the probes";
  // Extrapolated to 2: 3 x the second probe minus 2 x the first.
  EXPECT_NEAR(a.variance_at(2.0, 0)[1], (9.0 + 4.0) * 4e-4, 1e-15);
  EXPECT_NEAR(a.variance_at(5.0, 0)[1], (9.0 + 4.0) * 4e-4, 1e-15) << "clamped to the bound like the change";
  EXPECT_DOUBLE_EQ(linear_axis("b", 0.2, 0.1).variance_at(1.0, 0)[1], 0.0) << "no variances given: exact";
}

TEST(GapFit, TheDevianceWeighsAResidualAgainstBothUncertainties)
{
  const SignatureAxis a = uncertain_axis("a", 0.2, 0.0, 3e-4); // change of feature 1 at 1.0: 0.2
  const std::vector<Observation> o{{0, 1, 1.5, 1.0, 0.01}};   // residual 0.5 - 0.2 = 0.3 at theta 1
  const double s2 = 1e-4, v = 3e-4;
  EXPECT_NEAR(gap_chi2({&a}, {1.0}, o), 0.09 / (s2 + v) + std::log(1.0 + v / s2), 1e-9);
  EXPECT_NEAR(gap_chi2({&a}, {0.0}, o), 0.25 / s2, 1e-9) << "the model as it is: the plain chi2";
}

TEST(GapFit, APackingsCommonDepartureCountsOnceWhereItsFeaturesAreCorrelated)
{
  // Peak and residual (features 1 and 4) correlated 0.8 between packings, the dilation rate (6)
  // 0.5 with the peak: a lab one sigma above the model on both ratios is one strong packing,
  // one above on the peak and one below on the residual is not.
  const std::size_t nf = feature_specs().size();
  auto correlated = std::make_shared<PackingCorrelation>();
  correlated->matrix = Eigen::MatrixXd::Identity(Eigen::Index(nf), Eigen::Index(nf));
  correlated->matrix(1, 4) = correlated->matrix(4, 1) = 0.8;
  correlated->matrix(1, 6) = correlated->matrix(6, 1) = 0.5;
  const auto observe = [&](double peak, double residual) {
    std::vector<Observation> o{{0, 1, 1.0 + peak, 1.0, 0.1}, {0, 4, 1.0 + residual, 1.0, 0.1}};
    for (Observation& x : o)
      x.correlation = correlated;
    return o;
  };
  EXPECT_NEAR(gap_chi2({}, {}, observe(0.1, 0.1)), 2.0 / 1.8, 1e-9) << "(1, 1) R^-1 (1, 1)";
  EXPECT_NEAR(gap_chi2({}, {}, observe(0.1, -0.1)), 2.0 / 0.2, 1e-9) << "against the packings' grain";
  std::vector<Observation> independent = observe(0.1, 0.1);
  for (Observation& x : independent)
    x.correlation = nullptr;
  EXPECT_NEAR(gap_chi2({}, {}, independent), 2.0, 1e-9);
  // Half of each variance is reading noise, which packings do not share: the correlation is halved.
  std::vector<Observation> read = observe(0.1, 0.1);
  for (Observation& x : read)
    x.reading_variance = 0.5 * 0.01;
  EXPECT_NEAR(gap_chi2({}, {}, read), 2.0 / 1.4, 1e-9);
  // Another stress is another draw; each curve's part is its features alone. At stress 0 the
  // peak +1 sigma and the dilation rate +2: (1 + 4 - 2 x 0.5 x 2) / (1 - 0.25) = 4.
  const std::vector<Observation> two{{0, 1, 1.1, 1.0, 0.1, 0.0, 0.0, correlated},
                                     {0, 6, 1.2, 1.0, 0.1, 0.0, 0.0, correlated},
                                     {1, 1, 1.1, 1.0, 0.1, 0.0, 0.0, correlated}};
  double stress = 0.0, dilation = 0.0;
  EXPECT_NEAR(gap_chi2({}, {}, two, &stress, &dilation), 4.0 + 1.0, 1e-9);
  EXPECT_NEAR(stress, 1.0 + 1.0, 1e-9);
  EXPECT_NEAR(dilation, 4.0, 1e-9) << "the dilation rate alone at 0 kPa: (0.2 / 0.1)^2";
  // With an identity correlation the deviance is the plain one, the signature's variance and the
  // scatter excess included.
  SignatureAxis a = uncertain_axis("a", 0.2, 0.1, 3e-4);
  a.scatter_excess = {FeatureValues(nf, 0.0), FeatureValues(nf, 4e-4), FeatureValues(nf, 1e-3)};
  std::vector<Observation> plain{{0, 1, 1.5, 1.0, 0.01, 1.5, 2e-5}, {0, 4, 0.9, 1.0, 0.02, 1.5, 1e-4}};
  std::vector<Observation> identity = plain;
  auto none = std::make_shared<PackingCorrelation>();
  none->matrix = Eigen::MatrixXd::Identity(Eigen::Index(nf), Eigen::Index(nf));
  for (Observation& x : identity)
    x.correlation = none;
  for (double theta : {0.0, 0.3, 1.0, 1.7})
    EXPECT_NEAR(gap_chi2({&a}, {theta}, identity), gap_chi2({&a}, {theta}, plain), 1e-9) << theta;
}

TEST(GapVerdict, AFitThatLeavesTheLabFarFromTheModelSaysNoCandidateExplainsIt)
{
  CandidateFit close;
  close.chi2 = 56.3; // LIGGGHTS' rough walls re-fitted (bench/gap_blind/README.md, seventh look): 2.1 a feature
  close.observations = 27;
  EXPECT_EQ(beyond_the_candidates(close, 2), "");
  CandidateFit far = close;
  far.chi2 = 3096.4; // its loose specimen, every value at a bound
  const std::string said = beyond_the_candidates(far, 12);
  EXPECT_TRUE(mentions(said, {"no candidate explains the lab", "chi2 = 3096 over 27 features (12 of them beyond 2 sigma",
                              "the direction of the gap, not its cause"})) << said;
}

TEST(GapFit, ThePackingsCorrelationIsMeasuredAndShrunkByItsSamples)
{
  // Packings whose residual follows their peak (0.9) and whose other features are their own.
  const std::size_t nf = feature_specs().size();
  const auto draw = [&](std::size_t seeds) {
    std::mt19937 random(7);
    std::normal_distribution<double> normal;
    std::vector<std::vector<FeatureValues>> by(3);
    std::vector<FeatureValues> mean(3, FeatureValues(nf, 0.0));
    for (std::size_t i = 0; i < 3; ++i)
    {
      for (std::size_t s = 0; s < seeds; ++s)
      {
        FeatureValues f(nf);
        for (double& x : f)
          x = normal(random);
        f[4] = 0.9 * f[1] + std::sqrt(1.0 - 0.81) * f[4];
        by[i].push_back(f);
        for (std::size_t k = 0; k < nf; ++k)
          mean[i][k] += f[k] / double(seeds);
      }
    }
    return packing_correlation(by, mean, FeatureValues(nf, 1.0));
  };
  const PackingCorrelation many = draw(100), few = draw(3), one = draw(1);
  EXPECT_EQ(many.samples, 300u);
  EXPECT_LT(many.shrinkage, 0.3);
  EXPECT_NEAR(many.matrix(1, 4) / (1.0 - many.shrinkage), 0.9, 0.05) << "measured, then shrunk";
  EXPECT_LT(std::abs(many.matrix(1, 6)), 0.2) << "unrelated features";
  EXPECT_DOUBLE_EQ(many.matrix(3, 1), 0.0) << "softening is not fitted: left out";
  EXPECT_DOUBLE_EQ(many.matrix(3, 3), 1.0);
  EXPECT_GT(few.shrinkage, many.shrinkage) << "nine samples: more of the identity";
  EXPECT_EQ(one.samples, 3u);
  EXPECT_DOUBLE_EQ(one.shrinkage, 1.0) << "three samples: nothing measured";
  EXPECT_TRUE(one.matrix.isIdentity());
}

TEST(GapFit, ALabWithAnEffectIsJudgedByTheScatterOfTheModelWithIt)
{
  // Probes at 0.5 and 1 (of 0..2) where packings scatter more than at the model's value: the
  // excess is linear from the model's value to the first probe, between the probes, and held
  // beyond the last (a variance is not extrapolated).
  SignatureAxis a = linear_axis("a", 0.2, 0.0);
  const std::size_t nf = feature_specs().size();
  a.scatter_excess = {FeatureValues(nf, 0.0), FeatureValues(nf, 4e-4), FeatureValues(nf, 1e-3)};
  EXPECT_DOUBLE_EQ(a.scatter_excess_at(0.0, 0)[1], 0.0);
  EXPECT_NEAR(a.scatter_excess_at(0.25, 1)[1], 2e-4, 1e-15) << "halfway to the first probe";
  EXPECT_NEAR(a.scatter_excess_at(0.75, 0)[1], 7e-4, 1e-15) << "between the probes";
  EXPECT_NEAR(a.scatter_excess_at(2.0, 0)[1], 1e-3, 1e-15) << "held beyond the last probe";

  // A lab at theta = 1 that departs from the mean change by 0.05 (5 sigma of the model's own
  // scatter): with the excess its packing weight carries, the departure costs less; the same
  // variance around a lab that does not depart costs its log term.
  const std::vector<Observation> departs{{0, 1, 1.25, 1.0, 0.01, 1.5}}; // change 0.2, residual 0.05
  const std::vector<Observation> on_the_mean{{0, 1, 1.2, 1.0, 0.01, 1.5}};
  const double s2 = 1e-4, e = 1.5 * 1e-3;
  EXPECT_NEAR(gap_chi2({&a}, {1.0}, departs), 0.0025 / (s2 + e) + std::log(1.0 + e / s2), 1e-9);
  EXPECT_NEAR(gap_chi2({&a}, {1.0}, on_the_mean), std::log(1.0 + e / s2), 1e-9);
  Observation no_weight = departs.front();
  no_weight.packing_weight = 0.0;
  EXPECT_NEAR(gap_chi2({&a}, {1.0}, {no_weight}), 0.0025 / s2, 1e-9) << "no packing weight: the excess is not the lab's";
  EXPECT_LT(gap_chi2({&a}, {1.0}, departs), gap_chi2({&a}, {1.0}, {no_weight}));
}

TEST(GapFit, ANoisySignatureExplainsLessThanAnExactOneOfTheSameChange)
{
  // Two candidates that predict the same change; one's probes are uncertain. It must not win by
  // its uncertainty: the deviance charges ln(1 + v/sigma^2) at every observation it stretches over.
  const SignatureAxis exact = linear_axis("a", 0.2, 0.1), noisy = uncertain_axis("b", 0.2, 0.1, 1e-3);
  const auto o = observed(exact, 0.8);
  const CandidateFit e = fit_candidate("a", {"a"}, {&exact}, o), n = fit_candidate("b", {"b"}, {&noisy}, o);
  EXPECT_NEAR(e.values[0], 0.8, 1e-3);
  EXPECT_NEAR(n.values[0], 0.8, 0.05) << "the same change, found through the noise";
  EXPECT_LT(e.chi2, 1e-6);
  EXPECT_GT(n.chi2, 4.0 * std::log(1.0 + 0.1 * 1e-3 / 1e-4)) << "at least the log term of the four observations";
  // And a gap the noisy candidate cannot explain costs it less than the exact one: its residuals
  // are divided by the larger variance.
  const auto wrong = observed(linear_axis("c", -0.2, -0.1), 1.0);
  EXPECT_LT(gap_chi2({&noisy}, {1.0}, wrong), gap_chi2({&exact}, {1.0}, wrong));
}

namespace
{
/// A ranked effect of `members` with the given BIC, against a re-fit of BIC 50 and chi2 20 + 20.
RankedEffect ranked(std::vector<std::string> members, double bic, double chi2_stress = 10.0, double chi2_dilation = 10.0)
{
  RankedEffect e;
  e.fit.members = members;
  for (const std::string& m : members)
    e.fit.name += (e.fit.name.empty() ? "" : "+") + m;
  e.fit.bic = bic;
  e.fit.chi2_stress = chi2_stress;
  e.fit.chi2_dilation = chi2_dilation;
  e.delta_bic = bic - 50.0;
  return e;
}
} // namespace

TEST(GapVerdict, AnEffectMustBeatTheRefitClearlyAndAPairMustBeatItsEffectAlone)
{
  CandidateFit refit;
  refit.name = "recalibration";
  refit.bic = 50.0;
  refit.chi2_stress = refit.chi2_dilation = 20.0;
  const auto verdict = [&](const std::vector<RankedEffect>& list) {
    const RankedEffect* v = choose_verdict(list, refit, true);
    return v ? v->fit.name : std::string("recalibration");
  };
  // 6 BIC units better is the margin; 5 is not enough.
  EXPECT_EQ(verdict({ranked({"box_gap"}, 44.0)}), "box_gap");
  EXPECT_EQ(verdict({ranked({"box_gap"}, 45.0)}), "recalibration");
  // Better on one curve only is not a verdict.
  EXPECT_EQ(verdict({ranked({"box_gap"}, 40.0, 5.0, 25.0)}), "recalibration");
  // A pair within 2 BIC of one of its effects alone: that effect; 3 better: the pair.
  EXPECT_EQ(verdict({ranked({"shape", "box_gap"}, 34.3), ranked({"box_gap"}, 34.4)}), "box_gap");
  EXPECT_EQ(verdict({ranked({"shape", "box_gap"}, 31.0), ranked({"box_gap"}, 34.4)}), "shape+box_gap");
  // An effect alone that does not stand out against the re-fit does not replace the pair.
  EXPECT_EQ(verdict({ranked({"cohesion", "density"}, 40.0), ranked({"density"}, 41.0, 25.0, 10.0)}),
            "cohesion+density");
  // Not one of the pair's effects: no say.
  EXPECT_EQ(verdict({ranked({"shape", "box_gap"}, 34.3), ranked({"cohesion"}, 34.4)}), "shape+box_gap");
}

TEST(GapFit, TheNullCandidateRefitsOnlyTheParametersTheGapNeeds)
{
  const SignatureAxis a = linear_axis("a", 0.2, 0.1), b = linear_axis("b", 0.0, -0.1);
  const auto one_needed = observed(a, 0.8);
  const CandidateFit nested = fit_nested_candidate("recalibration", {"recalibration"}, {&a, &b}, one_needed);
  ASSERT_EQ(nested.keys, std::vector<std::string>{"material.a"}) << "b is left at the model's value";
  EXPECT_NEAR(nested.values[0], 0.8, 1e-3);
  EXPECT_NEAR(nested.bic, fit_candidate("a", {"a"}, {&a}, one_needed).bic, 1e-9);
  // In a pair the effect's own axes are always fitted, the null's as the gap needs them.
  const SignatureAxis effect = linear_axis("e", 0.0, 0.0);
  const CandidateFit pair = fit_nested_candidate("e+recalibration", {"e", "recalibration"}, {&effect, &a, &b}, one_needed, 1);
  EXPECT_EQ(pair.keys, (std::vector<std::string>{"material.e", "material.a"}));
  // A gap that needs both gets both.
  std::vector<Observation> both_needed;
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t k : {std::size_t(1), std::size_t(6)})
      both_needed.push_back({s, k, 1.0 + a.at(0.6, s)[k] + b.at(0.4, s)[k], 1.0, 0.01});
  EXPECT_EQ(fit_nested_candidate("recalibration", {"recalibration"}, {&a, &b}, both_needed).keys.size(), 2u);
}

TEST(GapVerdict, AOneParameterEffectMeetsAOneParameterRefitOnEqualTerms)
{
  // The lab moved one of the model's parameters (a), plus a little of feature 3 that `mimic`,
  // an effect that otherwise looks like a, also gives. Against a two-parameter re-fit the
  // mimic would win by ln n for free; against the re-fit of a alone it must earn its margin.
  std::map<std::string, std::vector<SignatureAxis>> axes;
  axes["recalibration"] = {linear_axis("a", 0.2, 0.1), linear_axis("b", 0.0, -0.1)};
  // The mimic at a = 0.8's value gives the lab's rest exactly.
  const auto with_mimic = [&](double rest) {
    SignatureAxis mimic = linear_axis("mimic", 0.2, 0.1);
    for (std::size_t v = 0; v < mimic.values.size(); ++v)
      for (auto& at_stress : mimic.change[v])
        at_stress[3] = rest / 0.8 * mimic.values[v];
    axes["mimic"] = {mimic};
  };
  const auto lab = [&](double rest) {
    with_mimic(rest);
    std::vector<Observation> o;
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t k = 0; k < 9; ++k)
        o.push_back({s, k, 1.0 + axes["recalibration"][0].at(0.8, s)[k] + (k == 3 ? rest : 0.0), 1.0, 0.01});
    return o;
  };
  const auto named = [](const std::vector<RankedEffect>& ranked, const std::string& name) {
    return *std::find_if(ranked.begin(), ranked.end(), [&](const RankedEffect& e) { return e.fit.name == name; });
  };
  const auto verdict = [](const std::vector<RankedEffect>& ranked, const CandidateFit& null) {
    const RankedEffect* v = choose_verdict(ranked, null, true);
    return v ? v->fit.name : std::string("recalibration");
  };
  // The mimic explains a 1.3 sigma rest at each stress (chi2 3.4): more than ln 18 = 2.9 against
  // two re-fitted parameters, but not the 6 the verdict asks against the one that is needed.
  const std::vector<Observation> small_rest = lab(0.013);
  const std::vector<RankedEffect> small = rank_candidates({"recalibration", "mimic"}, axes, small_rest);
  const RankedEffect null = named(small, "recalibration");
  EXPECT_EQ(null.fit.keys, std::vector<std::string>{"material.a"});
  EXPECT_NEAR(named(small, "mimic").delta_bic, -2.0 * 1.3 * 1.3, 0.05);
  EXPECT_EQ(verdict(small, null.fit), "recalibration");
  const CandidateFit both = fit_candidate("recalibration", {"recalibration"},
                                          axes_of_members(axes, {"recalibration"}), small_rest);
  EXPECT_LT(named(small, "mimic").fit.bic - both.bic, -6.0) << "against both parameters re-fitted it would have won";
  // A rest of 2.5 sigma at each stress (chi2 12.5) is evidence for it.
  const std::vector<Observation> large_rest = lab(0.025);
  const std::vector<RankedEffect> large = rank_candidates({"recalibration", "mimic"}, axes, large_rest);
  EXPECT_NEAR(named(large, "mimic").delta_bic, -2.0 * 2.5 * 2.5, 0.1);
  EXPECT_EQ(verdict(large, named(large, "recalibration").fit), "mimic");
}

TEST(GapScatter, ANewPackingIsJudgedByTheStudentTOfTheScattersDegreesOfFreedom)
{
  EXPECT_DOUBLE_EQ(new_packing_variance_factor(6), 1.5) << "three seeds at three stresses";
  EXPECT_DOUBLE_EQ(new_packing_variance_factor(12), 1.2);
  EXPECT_DOUBLE_EQ(new_packing_variance_factor(3), 3.0) << "two seeds at three stresses: the t's own variance";
  EXPECT_DOUBLE_EQ(new_packing_variance_factor(2), 3.0) << "unbounded for a t; capped";
  EXPECT_DOUBLE_EQ(new_packing_variance_factor(0), 3.0);
  EXPECT_LT(new_packing_variance_factor(1000), 1.01) << "a well measured scatter is its own variance";
}

TEST(GapNullCalibration, ASeedOfTheModelIsTheLabAgainstTheMeanOfTheOthers)
{
  const std::size_t nf = feature_specs().size();
  // Two stresses, three seeds; every feature of seed j at stress i is 10 i + j, seed 2 failed at
  // the second stress.
  std::vector<std::vector<FeatureValues>> by_seed(2, std::vector<FeatureValues>(3, FeatureValues(nf)));
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t f = 0; f < nf; ++f)
        by_seed[i][j][f] = 10.0 * double(i) + double(j);
  by_seed[1][2] = FeatureValues(nf, std::nan(""));
  const FeatureValues scatter(nf, 0.5), factor(nf, 1.5);
  std::size_t fitted = 0;
  for (const FeatureSpec& spec : feature_specs())
    fitted += spec.fitted ? 1 : 0;

  const std::vector<Observation> first = own_packing_observations(by_seed, 0, scatter, factor);
  ASSERT_EQ(first.size(), 2 * fitted) << "every fitted feature at both stresses, nothing unfitted";
  for (const Observation& o : first)
  {
    EXPECT_TRUE(feature_specs()[o.feature].fitted);
    EXPECT_DOUBLE_EQ(o.lab, 10.0 * double(o.stress));
    // The others' mean: seeds 1 and 2 at the first stress, seed 1 alone where seed 2 failed.
    const double others = o.stress == 0 ? 2.0 : 1.0;
    EXPECT_DOUBLE_EQ(o.model, o.stress == 0 ? 1.5 : 11.0);
    EXPECT_DOUBLE_EQ(o.sigma, std::sqrt(1.5 * 0.25 * (1.0 + 1.0 / others)));
  }
  // The failed seed is a lab only where it ran.
  const std::vector<Observation> failed = own_packing_observations(by_seed, 2, scatter, factor);
  ASSERT_EQ(failed.size(), fitted);
  EXPECT_EQ(failed.front().stress, 0u);
  EXPECT_DOUBLE_EQ(failed.front().model, 0.5);
}

TEST(GapNullCalibration, ADrawIsJudgedOnlyOnWhatTheLabHas)
{
  // Peak points give the peak (and perhaps the residual) at each stress; a seed of the model
  // taken for the lab has every feature, and must be judged on the lab's few.
  std::vector<Observation> draw;
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t f : {std::size_t(1), std::size_t(4), std::size_t(6)})
      draw.push_back({s, f, 1.0, 1.0, 0.1});
  const std::vector<Observation> lab{{0, 1, 0.9, 1.0, 0.1}, {2, 1, 0.75, 1.0, 0.1}, {2, 4, 0.6, 1.0, 0.1}};
  const std::vector<Observation> kept = only_where_the_lab_is(draw, lab);
  ASSERT_EQ(kept.size(), 3u);
  for (const Observation& d : kept)
    EXPECT_TRUE((d.stress == 0 && d.feature == 1) || (d.stress == 2 && (d.feature == 1 || d.feature == 4)));
}

TEST(GapLab, ReplicatesAreGroupedWhateverTheOrderOfTheFiles)
{
  LabDataset lab;
  for (double kpa : {80.5, 41.4, 160.0, 40.0, 80.0, 40.7})
  {
    LabTest t;
    t.normal_stress = 1e3 * kpa;
    t.has_curve = false; // envelope points
    lab.tests.push_back(t);
  }
  const std::vector<double> s = lab_normal_stresses(lab);
  ASSERT_EQ(s.size(), 3u) << "41.4 is within 2 % of 40.7, 40.7 of 40: one stress";
  EXPECT_NEAR(s[0], 40.7e3, 1e-6) << "each stress is its tests' mean";
  EXPECT_NEAR(s[1], 80.25e3, 1e-6);
  EXPECT_NEAR(s[2], 160e3, 1e-6);
  const LabGroups g = group_lab_tests(lab, {40.7e3, 80.3e3, 160e3}, 8e-3);
  EXPECT_EQ(g.tests[0].size(), 3u);
  EXPECT_EQ(g.tests[1].size(), 2u);
  EXPECT_EQ(g.tests[2].size(), 1u);
}

TEST(GapLab, EachGroupBelongsToTheNearestStressAndReplicatesShareTheShortestRange)
{
  LabDataset lab;
  const auto test = [](double kpa, double mm)
  {
    LabTest t;
    t.normal_stress = 1e3 * kpa;
    for (int k = 0; k <= 10; ++k)
      t.shear_displacement.push_back(1e-3 * mm * k / 10.0);
    return t;
  };
  lab.tests = {test(40.0, 10.0), test(40.6, 3.0), test(80.0, 6.0), test(160.0, 12.0)};
  const LabGroups g = group_lab_tests(lab, {40e3, 80e3, 160e3}, 8e-3);
  ASSERT_EQ(g.tests.size(), 3u);
  EXPECT_EQ(g.tests[0].size(), 2u);
  EXPECT_EQ(g.tests[1].size(), 1u);
  EXPECT_EQ(g.tests[2].size(), 1u);
  EXPECT_DOUBLE_EQ(g.range[0], 3e-3) << "the longer replicate is read over the shorter one's range";
  EXPECT_DOUBLE_EQ(g.range[1], 6e-3);
  EXPECT_DOUBLE_EQ(g.range[2], 8e-3) << "at most what the model shears";
}

TEST(GapNullCalibration, APackingOfTheModelThatFavouredAnEffectRaisesTheMargin)
{
  EXPECT_DOUBLE_EQ(verdict_margin({}), 6.0) << "no draws: the strong-evidence margin";
  EXPECT_DOUBLE_EQ(verdict_margin({{0, "", std::nan("")}, {1, "shape", -2.5}}), 6.0) << "a draw inside it changes nothing";
  EXPECT_DOUBLE_EQ(verdict_margin({{0, "shape", -8.5}, {1, "box_gap", -3.0}, {2, "", std::nan("")}}), 8.5);

  // An effect 7 units ahead of the re-fit is the verdict at the margin of 6, not at 8.5.
  CandidateFit refit;
  refit.name = "recalibration";
  refit.bic = 50.0;
  refit.chi2_stress = refit.chi2_dilation = 20.0;
  const std::vector<RankedEffect> list{ranked({"shape"}, 43.0)};
  ASSERT_NE(choose_verdict(list, refit, true, 6.0), nullptr);
  EXPECT_EQ(choose_verdict(list, refit, true, 6.0)->fit.name, "shape");
  EXPECT_EQ(choose_verdict(list, refit, true, 8.5), nullptr);
}

TEST(GapVerdict, AFitAtTheEndOfItsRangeIsCalledABound)
{
  SignatureAxis porosity;
  porosity.key = "specimen.porosity";
  porosity.off = 0.444;
  porosity.lower = 0.444;
  porosity.upper = 0.49;
  SignatureAxis friction;
  friction.key = "material.friction";
  friction.off = 0.3;
  friction.lower = 0.05;
  friction.upper = 0.8;
  CandidateFit fit;
  fit.values = {0.49, 0.05}; // both at an end away from their effect-off value
  auto notes = notes_on_range(fit, {&porosity, &friction});
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_TRUE(mentions(notes[0], {"specimen.porosity = 0.49", "bound, not an estimate"})) << notes[0];
  EXPECT_TRUE(mentions(notes[1], {"material.friction = 0.05"})) << notes[1];
  // Inside the range, or at the end where the effect is off (no effect needed): nothing to say.
  fit.values = {0.444, 0.31};
  EXPECT_TRUE(notes_on_range(fit, {&porosity, &friction}).empty());
  // Inside the range but beyond the probes: the signature is extrapolated there.
  friction.values = {0.2, 0.3, 0.45};
  fit.values = {0.444, 0.6};
  notes = notes_on_range(fit, {&porosity, &friction});
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(mentions(notes[0], {"material.friction = 0.6", "beyond the probes (0.2 to 0.45)", "extrapolated"}))
    << notes[0];
  fit.values = {0.444, 0.45};
  EXPECT_TRUE(notes_on_range(fit, {&porosity, &friction}).empty()) << "at the last probe: measured";
}

TEST(GapLab, ReadsAFolderOfTestsAndItsDatasetFile)
{
  const TempDir dir;
  write(dir / "lab/a.csv", lab_csv(40));
  write(dir / "lab/b.csv", lab_csv(80));
  write(dir / "lab/c.csv", lab_csv(80.5));
  write(dir / "lab/dataset.toml", "[specimen]\ndiameter_min = 1.0e-3\ndiameter_max = 2.0e-3\n[uncertainty]\nshear_stress_kPa = 2.0\n");
  write(dir / "lab/answer_key.toml", "this is not for the diagnosis");
  const LabDataset lab = read_lab_dataset(dir / "lab");
  ASSERT_EQ(lab.tests.size(), 3u);
  EXPECT_EQ(lab_normal_stresses(lab).size(), 2u) << "80 and 80.5 kPa are replicates";
  EXPECT_DOUBLE_EQ(lab.tests[0].normal_stress, 40e3);
  EXPECT_DOUBLE_EQ(lab.tests[0].shear_displacement.back(), 5e-3);
  EXPECT_DOUBLE_EQ(lab.uncertainty.shear_stress, 2e3);
  EXPECT_TRUE(lab.notes.empty()) << lab.notes.front();
  ASSERT_EQ(lab.known.size(), 2u);
  for (const fs::path& f : lab.files_read)
    EXPECT_EQ(f.filename().string().find("answer"), std::string::npos) << f << " was read";
  // An uncertainty in pascals (2000 "kPa") would make every gap vanish: said.
  write(dir / "lab/dataset.toml", "[uncertainty]\nshear_stress_kPa = 2000\n");
  const LabDataset vague = read_lab_dataset(dir / "lab");
  ASSERT_EQ(vague.notes.size(), 1u);
  EXPECT_TRUE(mentions(vague.notes[0], {"uncertainty of a shear stress reading (2000 kPa)", "smallest peak (32 kPa)"}))
    << vague.notes[0];
}

TEST(GapLab, ReadsAnEnvelopeFile)
{
  const LabDataset lab = read_lab_dataset(fs::path(SHEARBOX_SOURCE_DIR) / "resources/reference/lab_envelope.csv");
  EXPECT_TRUE(lab.envelope_only);
  ASSERT_EQ(lab.tests.size(), 3u);
  EXPECT_DOUBLE_EQ(lab.tests[2].peak_shear_stress, 120e3);
}

TEST(GapLab, TakesWhatTheLabKnowsInTheParametersOwnTypesAndCsvInAnyCase)
{
  const TempDir dir;
  write(dir / "lab/A.CSV", lab_csv(40));
  write(dir / "lab/b.csv", lab_csv(80));
  write(dir / "lab/dataset.toml", "[specimen]\nscale = 3\n[material]\ndensity = 2650\n");
  const LabDataset lab = read_lab_dataset(dir / "lab");
  EXPECT_EQ(lab.tests.size(), 2u) << "A.CSV is a test too";
  ASSERT_EQ(lab.known.size(), 2u);
  for (const auto& [key, value] : lab.known) // an integer in TOML is a number like any other
    EXPECT_TRUE(std::holds_alternative<double>(value)) << key;
}

TEST(GapLab, AQuotedNoteWithACommaIsOneField)
{
  const TempDir dir;
  write(dir / "lab/b.csv", lab_csv(80));
  // A spreadsheet's note column: quoted where it holds a comma or a quote, in any column.
  std::string text = "\"note\",shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa,\n";
  for (int k = 0; k <= 50; ++k)
    text += fmt::format("{},{},{},{},40,\n", k == 7 ? "\"pause, reload \"\"B\"\"\"" : k == 8 ? " \"\" " : "ok", 0.1 * k,
                        32.0 * std::min(1.0, k / 10.0), 0.02 * k);
  write(dir / "lab/a.csv", text);
  const LabDataset lab = read_lab_dataset(dir / "lab");
  ASSERT_EQ(lab.tests.size(), 2u);
  const LabTest& a = lab.tests[0].normal_stress < lab.tests[1].normal_stress ? lab.tests[0] : lab.tests[1];
  ASSERT_EQ(a.shear_displacement.size(), 51u);
  EXPECT_NEAR(a.shear_stress[7], 22.4e3, 1e-6);
  EXPECT_NEAR(a.shear_displacement[8], 0.8e-3, 1e-12);
  // An unquoted comma inside a value still splits it, and is named.
  write(dir / "lab/a.csv", "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n"
                           "0,0,0,40\n0.1,1,5,0.01,40\n");
  EXPECT_TRUE(mentions(read_error(dir / "lab"), {"a.csv:3: 5 values, the header has 4 columns (a comma inside a value"}))
    << read_error(dir / "lab");
  // A spreadsheet's row of units under the header.
  write(dir / "lab/a.csv", "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n"
                           "mm,kPa,mm,kPa\n0,0,0,40\n");
  EXPECT_TRUE(mentions(read_error(dir / "lab"), {"a.csv:2: column shear_displacement_mm: 'mm' is not a finite number (a "
                                                 "row of units under the header?"}))
    << read_error(dir / "lab");
}

TEST(GapLab, AnEnvelopePointMayLackItsResidual)
{
  const TempDir dir;
  write(dir / "envelope.csv", "normal_stress_kPa,peak_shear_stress_kPa,residual_shear_stress_kPa\n"
                              "40,36,28\n80,64,\n160,120\n");
  const LabDataset lab = read_lab_dataset(dir / "envelope.csv");
  ASSERT_EQ(lab.tests.size(), 3u);
  EXPECT_DOUBLE_EQ(lab.tests[0].residual_shear_stress, 28e3);
  EXPECT_LT(lab.tests[1].residual_shear_stress, 0.0) << "an empty cell: not given";
  EXPECT_LT(lab.tests[2].residual_shear_stress, 0.0) << "a row cut off before it: not given";
  write(dir / "bad.csv", "normal_stress_kPa,peak_shear_stress_kPa\n40,\n80,64\n");
  EXPECT_TRUE(mentions(read_error(dir / "bad.csv"), {"bad.csv:2", "no value in column peak_shear_stress_kPa"}))
    << "the peak is needed";
}

TEST(GapLab, NamesEveryProblemOfABadFolder)
{
  const TempDir dir;
  write(dir / "bad/metres.csv", lab_csv(40, 1e-3));
  write(dir / "bad/pascals.csv", lab_csv(80, 1.0, 1e3));
  write(dir / "bad/nocolumn.csv", "shear_displacement_mm,shear_stress_kPa\n0,1\n");
  std::string back = lab_csv(160);
  back += "1.0,5,0.1,160\n";
  write(dir / "bad/back.csv", back);
  write(dir / "bad/dataset.toml", "[material]\nfriction = 0.5\n");
  const std::string e = read_error(dir / "bad");
  EXPECT_TRUE(mentions(e, {"metres.csv", "looks like metres"})) << e;
  EXPECT_TRUE(mentions(e, {"pascals.csv", "looks like pascals"})) << e;
  EXPECT_TRUE(mentions(e, {"nocolumn.csv", "vertical_displacement_mm", "normal_stress_kPa"})) << e;
  EXPECT_TRUE(mentions(e, {"back.csv:53", "goes back"})) << e;
  EXPECT_TRUE(mentions(e, {"material.friction", "not something the diagnosis takes"})) << e;

  write(dir / "one/a.csv", lab_csv(40));
  EXPECT_TRUE(mentions(read_error(dir / "one"), {"one normal stress only"}));
  fs::create_directories(dir / "empty");
  EXPECT_TRUE(mentions(read_error(dir / "empty"), {"holds no .csv"}));
  EXPECT_TRUE(mentions(read_error(dir / "missing"), {"does not exist"}));
}

/// lab_csv's test with one column changed by `edit(row, u_mm, tau, v, sigma)` (kPa, mm).
std::string edited_lab_csv(double sigma_kpa, const std::function<void(int, double&, double&, double&, double&)>& edit)
{
  std::string text = "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n";
  for (int k = 0; k <= 50; ++k)
  {
    double u = 0.1 * k, tau = 0.8 * sigma_kpa * std::min(1.0, k / 10.0), v = 0.02 * k, sigma = sigma_kpa;
    edit(k, u, tau, v, sigma);
    text += fmt::format("{},{},{},{}\n", u, tau, v, sigma);
  }
  return text;
}

TEST(GapLab, UnitAndSignSlipsThatWouldChangeTheModelAreNamed)
{
  const TempDir dir;
  write(dir / "bad/ok.csv", lab_csv(160));
  write(dir / "bad/cm.csv", edited_lab_csv(40, [](int, double& u, double&, double&, double&) { u /= 10; }));
  write(dir / "bad/um.csv", edited_lab_csv(50, [](int, double&, double&, double& v, double&) { v *= 1000; }));
  write(dir / "bad/tau_pa.csv", edited_lab_csv(60, [](int, double&, double& t, double&, double&) { t *= 1000; }));
  write(dir / "bad/both_pa.csv", edited_lab_csv(65, [](int, double&, double& t, double&, double& s) { t *= 1000; s *= 1000; }));
  write(dir / "bad/negative_tau.csv", edited_lab_csv(70, [](int, double&, double& t, double&, double&) { t = -t; }));
  write(dir / "bad/negative_u.csv", edited_lab_csv(90, [](int, double& u, double&, double&, double&) { u = -u; }));
  write(dir / "bad/dead_cap.csv", edited_lab_csv(100, [](int, double&, double&, double& v, double&) { v = 0; }));
  write(dir / "bad/two_stresses.csv",
        edited_lab_csv(110, [](int k, double&, double&, double&, double& s) { s = k < 25 ? 40 : 80; }));
  write(dir / "bad/negative_sigma.csv", edited_lab_csv(120, [](int, double&, double&, double&, double& s) { s = -s; }));
  write(dir / "bad/Dataset.toml", "[specimen]\nporosity = 0.4\n");
  const std::string e = read_error(dir / "bad");
  EXPECT_TRUE(mentions(e, {"cm.csv: the test shears only 0.5 mm", "centimetres"})) << e;
  EXPECT_TRUE(mentions(e, {"um.csv: the vertical displacement moves 1000 mm over 5 mm", "micrometres"})) << e;
  EXPECT_TRUE(mentions(e, {"tau_pa.csv: the shear stress reaches 800 times the normal stress", "same unit"})) << e;
  EXPECT_TRUE(mentions(e, {"both_pa.csv: a normal stress of 6.5e+04", "looks like pascals"})) << e;
  EXPECT_TRUE(mentions(e, {"negative_tau.csv: the shear stress never exceeds 0 times", "negative"})) << e;
  EXPECT_TRUE(mentions(e, {"negative_u.csv: the shear displacement runs from 0 down to -5 mm", "reverse its sign"})) << e;
  EXPECT_TRUE(mentions(e, {"dead_cap.csv: vertical_displacement_mm is 0 in every row"})) << e;
  EXPECT_TRUE(mentions(e, {"two_stresses.csv: the normal stress steps from 40 to 80 kPa"})) << e;
  EXPECT_TRUE(mentions(e, {"negative_sigma.csv: the normal stress is -120 kPa", "compression is positive"})) << e;
  EXPECT_TRUE(mentions(e, {"Dataset.toml: not read", "exactly dataset.toml"})) << e;
  EXPECT_FALSE(mentions(e, {"ok.csv"})) << e;

  // What is not a slip: a ramp to the load at the start, servo wander, macOS's ._ files, a cap
  // that only settles (a loose sand, noted), gauges that start far from zero, a load held over a
  // shrinking area (noted), and box sizes in metres.
  write(dir / "good/ramp.csv", edited_lab_csv(40, [](int k, double&, double&, double&, double& s) {
    s = k < 5 ? 8.0 * k : s * (1.0 + 0.03 * std::sin(k)); }));
  write(dir / "good/loose.csv", edited_lab_csv(80, [](int, double&, double&, double& v, double&) { v = -v / 4; }));
  write(dir / "good/gauges.csv", edited_lab_csv(120, [](int, double& u, double&, double& v, double&) {
    u += 30.0;
    v += 12.5; }));
  write(dir / "good/shrinking_area.csv", edited_lab_csv(160, [](int, double& u, double&, double&, double& s) {
    u *= 3.0; // 15 mm in a 60 mm box
    s *= 60.0 / (60.0 - u); }));
  write(dir / "good/._ramp.csv", std::string("\0\x05\x16\x07", 4));
  write(dir / "good/dataset.toml", "[box]\nlength = 0.06\n");
  write(dir / "good/dataset.toml.bak", "[box]\nlength = 0.1\n");
  const LabDataset lab = read_lab_dataset(dir / "good");
  ASSERT_EQ(lab.tests.size(), 4u);
  EXPECT_NEAR(lab.tests[0].normal_stress, 40e3, 1.3e3) << "the median, not the mean with the ramp";
  ASSERT_EQ(lab.notes.size(), 3u);
  std::string notes;
  for (const std::string& n : lab.notes)
    notes += n + "\n";
  EXPECT_TRUE(mentions(notes, {"loose.csv: the cap only goes down", "positive for dilation"})) << notes;
  EXPECT_TRUE(mentions(notes, {"shrinking_area.csv: the normal stress drifts from", "a constant load over a shrinking area"}))
    << notes;
  EXPECT_TRUE(mentions(notes, {"dataset.toml.bak is not read (only dataset.toml is)"})) << notes;
  EXPECT_FALSE(mentions(notes, {"gauges.csv"})) << notes;
  write(dir / "good/dataset.toml", "[box]\nlength = 60\n[test]\nshear_velocity = 5\n");
  const std::string toml_error = read_error(dir / "good");
  EXPECT_TRUE(mentions(toml_error, {"dataset.toml: box.length = 60 m", "millimetres"})) << toml_error;
  EXPECT_TRUE(mentions(toml_error, {"dataset.toml: test.shear_velocity = 5 m/s", "faster than any shear box"}))
    << toml_error;
  // A logger that went on recording the unloading: the rows that do not shear are left out, said.
  write(dir / "tail/ok.csv", lab_csv(160));
  // Recorded for longer than it sheared, so that the unloading rows would move the median too.
  write(dir / "tail/unloading.csv", edited_lab_csv(40, [](int k, double& u, double& t, double&, double& s) {
    u = std::min(0.2 * k, 4.0); // 4 mm in 20 rows, then 30 more at 4 mm
    if (k > 20)
      t *= (50 - k) / 30.0, s *= (50 - k) / 30.0; }));
  const LabDataset tail = read_lab_dataset(dir / "tail");
  const LabTest& unloading = tail.tests[0].normal_stress < tail.tests[1].normal_stress ? tail.tests[0] : tail.tests[1];
  EXPECT_EQ(unloading.shear_displacement.size(), 21u) << "rows 0 to 20 shear, to 4 mm";
  EXPECT_DOUBLE_EQ(unloading.normal_stress, 40e3) << "the unloading does not pull the median down";
  ASSERT_EQ(tail.notes.size(), 1u);
  EXPECT_TRUE(mentions(tail.notes[0], {"unloading.csv: the last 30 rows (lines 23 to 52) do not shear", "stays at 4 mm",
                                       "they are not used"})) << tail.notes[0];
  // A test that was refused says nothing of its rows; one that hardly moves is named for its unit.
  write(dir / "tail/metres.csv", edited_lab_csv(80, [](int k, double& u, double&, double&, double&) {
    u = k > 40 ? 0.004 : 1e-4 * k; }));
  const std::string metres = read_error(dir / "tail");
  EXPECT_TRUE(mentions(metres, {"metres.csv: the shear displacement moves only", "looks like metres"})) << metres;
  EXPECT_FALSE(mentions(metres, {"do not shear"})) << metres;
  fs::remove(dir / "tail/metres.csv");
  // A 12 mm test written in centimetres reads 1.2 "mm": past the refusal, said in a note.
  write(dir / "cm/ok.csv", lab_csv(160));
  write(dir / "cm/twelve.csv", edited_lab_csv(40, [](int, double& u, double&, double&, double&) { u *= 1.2 / 5.0; }));
  const LabDataset cm = read_lab_dataset(dir / "cm");
  ASSERT_EQ(cm.notes.size(), 1u);
  EXPECT_TRUE(mentions(cm.notes[0], {"twelve.csv: the test shears only 1.2 mm", "centimetres?"})) << cm.notes[0];
  write(dir / "tail/unloading.csv", edited_lab_csv(40, [](int k, double& u, double&, double&, double&) {
    if (k > 40)
      u = 4.0 - 0.1 * (k - 40); })); // sheared back: refused, not cut off
  EXPECT_TRUE(mentions(read_error(dir / "tail"), {"unloading.csv:43: the shear displacement goes back"}))
    << read_error(dir / "tail");
  // Slips the lengths' own check lets through: a gap in millimetres, a density in g/cm^3.
  write(dir / "good/dataset.toml", "[box]\ngap = 0.5\n[material]\ndensity = 2.65\n[specimen]\ndiameter_min = 1.2\n");
  const std::string range_error = read_error(dir / "good");
  EXPECT_TRUE(mentions(range_error, {"dataset.toml: box.gap = 0.5 m is outside the usual range [0, 0.01]", "millimetres"}))
    << range_error;
  EXPECT_TRUE(mentions(range_error, {"dataset.toml: material.density = 2.65 kg/m^3 is outside", "g/cm^3"})) << range_error;
  EXPECT_TRUE(mentions(range_error, {"dataset.toml: specimen.diameter_min = 1.2 m is outside", "millimetres"}))
    << range_error;
  write(dir / "good/dataset.toml", "[specimen]\ndiameter_min = 2e-3\ndiameter_max = 1e-3\n");
  write(dir / "good/gauges.csv", "shear_displacement_mm\n1\n");
  const std::string both = read_error(dir / "good");
  EXPECT_TRUE(mentions(both, {"dataset.toml: specimen.diameter_min = 0.002 m is larger than specimen.diameter_max",
                              "gauges.csv: no column"})) << "named together: " << both;
  write(dir / "good/gauges.csv", lab_csv(120));
  write(dir / "good/dataset.toml", "[box]\ngap = 0.5e-3\n[material]\ndensity = 2650\n");
  EXPECT_NO_THROW((void)read_lab_dataset(dir / "good"));
}

TEST(GapLab, AnEnvelopeThatNoSandGivesIsNamed)
{
  const TempDir dir;
  write(dir / "e.csv", "normal_stress_kPa,peak_shear_stress_kPa,residual_shear_stress_kPa\n40,-36,\n80,64,70\n"
                       "160,1440,\n");
  const std::string e = read_error(dir / "e.csv");
  EXPECT_TRUE(mentions(e, {"e.csv:2: a peak of -36 kPa"})) << e;
  EXPECT_TRUE(mentions(e, {"e.csv:3: the residual (70 kPa) is above the peak (64 kPa)"})) << e;
  EXPECT_TRUE(mentions(e, {"e.csv:4: a peak of 1440 kPa at 160 kPa is 9 times"})) << e;
  write(dir / "h.csv", "normal_stress_kPa,peak_shear_stress_kPa\n");
  EXPECT_TRUE(mentions(read_error(dir / "h.csv"), {"h.csv: no data rows"}));
  // A column of where each peak came, left empty; a residual a hair above a peak read at a strain.
  write(dir / "ok.csv", "normal_stress_kPa,peak_shear_stress_kPa,residual_shear_stress_kPa,shear_displacement_mm\n"
                        "40,36,36.3,\n80,64,50,\n");
  EXPECT_EQ(read_error(dir / "ok.csv"), "(no error)");
}

TEST(GapLab, AStressRatioNoSandGivesIsNoted)
{
  // Within what is refused (0.05 to 5 times), a peak of 2.25 times the normal stress is noted.
  const TempDir dir;
  write(dir / "lab/ok.csv", lab_csv(160));
  write(dir / "lab/strong.csv", edited_lab_csv(40, [](int, double&, double& tau, double&, double&) { tau *= 2.8; }));
  const LabDataset lab = read_lab_dataset(dir / "lab");
  ASSERT_EQ(lab.notes.size(), 1u);
  EXPECT_TRUE(mentions(lab.notes[0], {"strong.csv: the peak shear stress is 2.24 times the normal stress (89.6 against "
                                      "40 kPa)", "are both columns in kPa?"})) << lab.notes[0];
  write(dir / "e.csv", "normal_stress_kPa,peak_shear_stress_kPa\n40,36\n80,6\n");
  const LabDataset envelope = read_lab_dataset(dir / "e.csv");
  ASSERT_EQ(envelope.notes.size(), 1u);
  EXPECT_TRUE(mentions(envelope.notes[0], {"e.csv: the peak shear stress is 0.075 times"})) << envelope.notes[0];
  write(dir / "e.csv", "normal_stress_kPa,peak_shear_stress_kPa\n40,36\n80,64\n");
  EXPECT_TRUE(read_lab_dataset(dir / "e.csv").notes.empty()) << "a sand's ratios say nothing";
}

TEST(GapCandidates, TheShippedFileHasTheNullCandidateAndKnownEffects)
{
  const auto candidates = load_candidates(default_candidates_path());
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates.front().name, "recalibration") << "the null candidate comes first";
  for (const Candidate& c : candidates)
    for (const CandidateParameter& p : c.parameters)
      EXPECT_EQ(p.probes.size(), 2u) << c.name;
}

TEST(GapCandidates, AFileWithoutTheNullCandidateIsRefused)
{
  const TempDir dir;
  write(dir / "c.toml", "[[candidate]]\nname = \"cohesion\"\n[[candidate.parameter]]\nkey = \"material.surface_tension\"\n"
                        "off = 0.0\nprobes = [1.0, 2.0]\nlower = 0.0\nupper = 3.0\n");
  try
  {
    (void)load_candidates(dir / "c.toml");
    FAIL() << "accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_TRUE(mentions(e.what(), {"recalibration"})) << e.what();
  }
  write(dir / "d.toml", "[[candidate]]\nname = \"magic\"\n");
  EXPECT_THROW((void)load_candidates(dir / "d.toml"), ConfigError);
}

TEST(GapCandidates, AnUnknownParameterInACandidatesSetIsRefusedWithItsLine)
{
  const TempDir dir;
  write(dir / "c.toml", "[[candidate]]\nname = \"recalibration\"\n"
                        "set = { \"material.fricton\" = 0.3 }\n[[candidate.parameter]]\n"
                        "key = \"material.friction\"\noff = \"model\"\nprobes = [0.2, 0.45]\nlower = 0.05\nupper = 0.8\n");
  try
  {
    (void)load_candidates(dir / "c.toml");
    FAIL() << "accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_TRUE(mentions(e.what(), {"c.toml:3", "material.fricton"})) << e.what();
  }
}

TEST(GapCandidates, AFitRangeBeyondTheParametersOwnIsRefused)
{
  // The fitted value is run again, so a range the parameter table refuses would fail only then.
  const TempDir dir;
  write(dir / "c.toml", "[[candidate]]\nname = \"recalibration\"\n[[candidate.parameter]]\n"
                        "key = \"material.rolling_damping\"\noff = 0.0\nprobes = [0.3, 1.0]\n"
                        "lower = 0.0\nupper = 1.5\n");
  try
  {
    (void)load_candidates(dir / "c.toml");
    FAIL() << "accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_TRUE(mentions(e.what(), {"c.toml:3", "[0, 1.5]", "material.rolling_damping"})) << e.what();
  }
}

namespace
{
/// What `shearbox study` leaves in a case's directory when it ends (beside case.toml and
/// config.toml): its record and a short curve of three shear points.
void write_finished_case(const fs::path& dir, const CaseRecord& record)
{
  write_case_record(dir / "status.toml", record);
  std::vector<CurvePoint> curve(3);
  for (std::size_t k = 0; k < curve.size(); ++k)
  {
    curve[k].stage = 3; // shear
    curve[k].shear_displacement = 1e-3 * double(k);
    curve[k].shear_stress = 30e3;
    curve[k].normal_stress = 40e3;
  }
  write_curves_csv(dir / "curves.csv", curve, false);
}
} // namespace

TEST(GapSignature, ARunThatWarnedCarriesItsWarningsIntoTheSignature)
{
  // One baseline case as `shearbox study` leaves it: its place, its record and its curve.
  const TempDir dir;
  const fs::path c = dir / "cases/baseline/normal_stress=40000_seed=1";
  fs::create_directories(c);
  std::ofstream(c / "case.toml") << "index = 0\nname = 'baseline/normal_stress=40000_seed=1'\nstudy = 'baseline'\n";
  std::ofstream(c / "config.toml") << to_toml(Parameters());
  CaseRecord record;
  record.status = "complete";
  record.warnings = "porosity 0.4301 at generation friction 0.1, below the target 0.444 - 0.005: the last "
                    "friction step compacted more than expected";
  write_finished_case(c, record);
  SignatureRequest request;
  request.stresses = {40e3};
  request.seeds = {1};
  const SignatureRuns runs = read_signature_runs(request, dir.path());
  ASSERT_TRUE(runs.baseline.at(0).at(0).ok()) << runs.baseline[0][0].error;
  EXPECT_EQ(runs.baseline[0][0].warnings, record.warnings);
}

TEST(GapSignature, ARunIsFoundByTheNameItsStudyGaveItAt1000KpaToo)
{
  // A study names 1000 kPa "normal_stress=1e+06": the signature must look for that name.
  const TempDir dir;
  SignatureRequest request;
  request.stresses = {40e3, 1e6};
  request.seeds = {1};
  std::size_t made = 0;
  for (const StudyCase& c : prepare_signature_study(request, dir.path()))
  {
    if (c.study != "baseline")
      continue;
    const fs::path d = dir / "cases" / c.name;
    fs::create_directories(d);
    std::ofstream(d / "case.toml") << "index = " << c.index << "\nname = '" << c.name << "'\nstudy = 'baseline'\n";
    std::ofstream(d / "config.toml") << to_toml(case_parameters(c));
    CaseRecord record;
    record.status = "complete";
    write_finished_case(d, record);
    ++made;
  }
  ASSERT_EQ(made, 2u);
  const SignatureRuns runs = read_signature_runs(request, dir.path());
  ASSERT_EQ(runs.baseline.size(), 2u);
  for (const auto& at_stress : runs.baseline)
    EXPECT_TRUE(at_stress.at(0).ok()) << at_stress[0].error;
}

TEST(GapBlindBenchmark, NoSourceOfShearboxNamesTheAnswerKey)
{
  // The diagnosis must not be able to read what made the blind data sets.
  const fs::path root = SHEARBOX_SOURCE_DIR;
  ASSERT_TRUE(fs::exists(root / "bench/gap_blind/truth/sets.toml"));
  const std::regex key("gap_blind|truth/|answers\\.csv");
  for (const char* dir : {"core", "app", "ui", "resources"})
    for (const auto& entry : fs::recursive_directory_iterator(root / dir))
      if (entry.is_regular_file())
      {
        std::ifstream in(entry.path());
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        EXPECT_FALSE(std::regex_search(text, key)) << entry.path() << " names the answer key";
      }
}
