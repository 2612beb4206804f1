// The claim verdicts of `shearbox report`, each on small made-up results whose verdict is known:
// the replicate scatter they rest on, a claim that holds, the same claim with the trend inside the
// scatter or reversed, and a claim whose cases are missing; the envelope fit; the fluctuation
// measure; and the snapshot measures of claims 9 and 10.
#include "study/claims.hpp"
#include "study/snapshot_measures.hpp"
#include "study/speed_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace
{
using namespace shearbox;

struct Made
{
  std::string figure = "5";
  double stress = 160e3;
  std::int64_t seed = -1;
  double peak = 1.0, residual = 0.8, final_mm = 1.0, contraction_mm = 0.0, max_dilation_mm = 1.0, rate = 0.3;
  double peak_at_mm = 3.0;
  Overrides set;
  std::string case_name;
};

CaseResult made(const Made& m)
{
  CaseResult c;
  c.figure = m.figure;
  c.case_name = m.case_name;
  c.name = m.figure + "/" + std::to_string(m.seed);
  c.parameters.set("test.normal_stress", m.stress);
  for (const auto& [k, v] : m.set)
  {
    c.parameters.set(k, v);
    c.varied.emplace_back(k, v);
  }
  if (m.seed >= 0)
    c.varied.emplace_back("specimen.seed", m.seed);
  CaseRecord r;
  r.status = "complete";
  r.summary.has_shear = true;
  r.summary.peak_stress_ratio = m.peak;
  r.summary.residual_stress_ratio = m.residual;
  r.summary.peak_displacement = 1e-3 * m.peak_at_mm;
  r.summary.final_vertical_displacement = 1e-3 * m.final_mm;
  r.summary.max_contraction = 1e-3 * m.contraction_mm;
  r.summary.max_contraction_displacement = 0.5e-3;
  r.summary.max_dilation = 1e-3 * m.max_dilation_mm;
  r.summary.max_dilation_rate = m.rate;
  c.record = r;
  return c;
}

/// Calibration replicates: two seeds at each stress, peaks 0.05 apart (pooled SD 0.0354).
std::vector<CaseResult> calibration(double peak160 = 0.77)
{
  std::vector<CaseResult> cases;
  for (double stress : {40e3, 80e3, 160e3})
    for (std::int64_t seed : {1, 2})
    {
      Made m;
      m.stress = stress;
      m.seed = seed;
      m.peak = (stress == 160e3 ? peak160 : 0.8) + (seed == 1 ? -0.025 : 0.025);
      m.residual = 0.6 + (seed == 1 ? -0.02 : 0.02);
      m.final_mm = 0.5 + (seed == 1 ? -0.05 : 0.05);
      m.contraction_mm = 0.05;
      cases.push_back(made(m));
    }
  return cases;
}

bool mentions_text(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const ClaimVerdict& claim(const std::vector<ClaimVerdict>& all, int k) { return all.at(static_cast<std::size_t>(k - 1)); }

const std::vector<LabPeak> lab{{40e3, 36e3}, {80e3, 64e3}, {160e3, 120e3}};
} // namespace

TEST(Claims, ReplicateScatterIsThePooledStandardDeviationOverSeeds)
{
  const Scatter s = replicate_scatter(calibration());
  EXPECT_EQ(s.replicate_groups, 3);
  EXPECT_NEAR(s.peak, 0.05 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.residual, 0.04 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.dilation, 0.1e-3 / std::sqrt(2.0), 1e-15);
}

TEST(Claims, SeedsAreReplicatesOnlyAtOneGrainScaleAndASweepIsJudgedByItsOwnScale)
{
  const auto at_scale = [](std::vector<CaseResult> cases, double scale)
  {
    for (CaseResult& c : cases)
      c.parameters.set("specimen.scale", scale);
    return cases;
  };
  // Seed 1 at x3 and seed 2 at x1 at each stress: no two runs of one setting, so no scatter.
  std::vector<CaseResult> mixed = calibration();
  for (std::size_t k = 0; k < mixed.size(); ++k)
    mixed[k].parameters.set("specimen.scale", k % 2 == 0 ? 3.0 : 1.0);
  EXPECT_EQ(replicate_scatter(mixed).replicate_groups, 0);
  for (const int k : {1, 2, 3})
  {
    const ClaimVerdict v = claim(judge_claims(mixed, lab), k);
    EXPECT_EQ(v.verdict, "not run");
    EXPECT_TRUE(mentions_text(v.findings.back(), "two or more grain scales (x1, x3)")) << v.findings.back();
  }

  const std::vector<CaseResult> x3 = at_scale(calibration(), 3.0);
  const Scatter s = replicate_scatter(x3);
  EXPECT_EQ(s.scales, std::vector<double>{3.0});
  EXPECT_NEAR(s.peak, 0.05 / std::sqrt(2.0), 1e-12);

  // Figure 8b at `sweep_scale` (one of them at `odd_scale`), beside the calibration `base`.
  const auto judge_8b = [&](const std::vector<CaseResult>& base, double sweep_scale, double odd_scale)
  {
    std::vector<CaseResult> cases = base;
    for (const double mu_r : {0.1, 0.5, 0.9})
    {
      Made m;
      m.figure = "8b";
      m.peak = 0.8 + 0.5 * mu_r;
      m.residual = 0.6;
      m.final_mm = 0.5 + mu_r;
      m.set = {{"material.friction", 0.6}, {"material.rolling_friction", mu_r},
               {"specimen.scale", mu_r == 0.9 ? odd_scale : sweep_scale}};
      cases.push_back(made(m));
    }
    return claim(judge_claims(cases, lab), 5);
  };
  const auto note = [](const ClaimVerdict& v)
  {
    for (const std::string& f : v.findings)
      if (mentions_text(f, "note: "))
        return f;
    return std::string();
  };
  EXPECT_EQ(judge_8b(x3, 3.0, 3.0).verdict, "holds");
  EXPECT_EQ(note(judge_8b(x3, 3.0, 3.0)), "");
  const ClaimVerdict at_x1 = judge_8b(x3, 1.0, 1.0);
  EXPECT_EQ(at_x1.verdict, "holds") << "a note is no part of the verdict";
  EXPECT_TRUE(mentions_text(note(at_x1), "no calibration replicates at x1: the limits come from the replicate scatter at x3"))
    << note(at_x1);
  const ClaimVerdict two_scales = judge_8b(x3, 1.0, 3.0);
  EXPECT_EQ(two_scales.verdict, "not run");
  EXPECT_TRUE(mentions_text(two_scales.findings.back(), "figure 8b's cases are at two or more grain scales (x1, x3)"));

  // x1 calibration replicates four times as tight as x3's: an x1 sweep is judged by them, and a
  // step of 0.05 in the peak (inside x3's limit 0.1, beyond x1's 0.025) counts.
  std::vector<CaseResult> x1 = at_scale(calibration(), 1.0);
  for (CaseResult& c : x1)
  {
    CurveSummary& r = c.record->summary;
    r.peak_stress_ratio = 0.8 + (r.peak_stress_ratio - 0.8) / 4.0;
  }
  std::vector<CaseResult> both = x3;
  both.insert(both.end(), x1.begin(), x1.end());
  const auto small_steps = [&](const std::vector<CaseResult>& base)
  {
    std::vector<CaseResult> cases = base;
    for (const double mu_r : {0.1, 0.5, 0.9})
    {
      Made m;
      m.figure = "8b";
      m.peak = 0.8 + 0.0625 * (mu_r - 0.1); // 0.05 from the first to the last
      m.residual = 0.6;
      m.final_mm = 0.5 + mu_r;
      m.set = {{"material.friction", 0.6}, {"material.rolling_friction", mu_r}, {"specimen.scale", 1.0}};
      cases.push_back(made(m));
    }
    return claim(judge_claims(cases, lab), 5);
  };
  EXPECT_EQ(small_steps(both).verdict, "holds") << "judged by the x1 replicates";
  EXPECT_EQ(note(small_steps(both)), "");
  EXPECT_EQ(small_steps(x3).verdict, "does not hold") << "judged by the x3 replicates";
}

TEST(Claims, AClaimJudgedOnUpScaledGrainsSaysItIsAProxyInItsCriterion)
{
  const auto criteria_at = [](double calibration_scale, double sweep_scale)
  {
    std::vector<CaseResult> cases = calibration();
    for (CaseResult& c : cases)
      c.parameters.set("specimen.scale", calibration_scale);
    const auto add = [&](const std::string& figure, Overrides set, const std::string& name = "")
    {
      Made m;
      m.figure = figure;
      m.case_name = name;
      m.set = std::move(set);
      m.set.emplace_back("specimen.scale", sweep_scale);
      cases.push_back(made(m));
    };
    for (const double x : {0.1, 0.9})
    {
      add("8b", {{"material.friction", 0.6}, {"material.rolling_friction", x}});
      add("9a", {{"material.friction", x}, {"material.rolling_friction", 0.2}});
      add("9b", {{"material.friction", x}, {"material.rolling_friction", 0.6}});
    }
    for (const char* name : {"dense", "medium", "loose"})
      add("10", {}, name);
    return judge_claims(cases, lab);
  };
  const std::string proxy = "Judged here on grains up-scaled x3, where the reference's are real size: a proxy";
  const auto x3 = criteria_at(3.0, 3.0);
  for (const int k : {1, 2, 3, 5, 6, 7})
  {
    EXPECT_NE(claim(x3, k).verdict, "not run") << k;
    EXPECT_TRUE(mentions_text(claim(x3, k).criterion, proxy)) << k << ": " << claim(x3, k).criterion;
  }
  EXPECT_FALSE(mentions_text(claim(x3, 4).criterion, "Judged here")) << "no figure 8a cases: not run, no proxy";
  EXPECT_FALSE(mentions_text(claim(x3, 8).criterion, "Judged here")) << "claim 8 is the up-scaling itself";
  const auto mixed = criteria_at(3.0, 1.0);
  EXPECT_TRUE(mentions_text(claim(mixed, 1).criterion, proxy));
  EXPECT_FALSE(mentions_text(claim(mixed, 5).criterion, "Judged here")) << "a real-size sweep is no proxy";
  const auto x1 = criteria_at(1.0, 1.0);
  for (const ClaimVerdict& v : x1)
    EXPECT_FALSE(mentions_text(v.criterion, "Judged here")) << v.claim;
}

TEST(Claims, TheSpeedCheckPairsEachFastCaseWithTheCalibrationCaseOfItsStressAndPacking)
{
  std::vector<CaseResult> cases = calibration(0.77);
  const auto fast = [](double stress, std::int64_t seed, double peak)
  {
    Made m;
    m.figure = "speed";
    m.stress = stress;
    m.seed = seed;
    m.peak = peak;
    m.residual = 0.58;
    m.final_mm = 0.45;
    m.set = {{"test.shear_velocity", 0.05}};
    return made(m);
  };
  cases.push_back(fast(160e3, 1, 0.775)); // seed 1 of the calibration peaks at 0.745
  cases.push_back(fast(40e3, 1, 0.775 + 0.2));
  cases.push_back(fast(100e3, 1, 0.775)); // no calibration case at this stress: not compared
  const Scatter scatter = replicate_scatter(cases);
  const std::vector<SpeedComparison> rows = compare_speeds(cases, scatter);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].normal_stress, 40e3);
  EXPECT_EQ(rows[1].normal_stress, 160e3);
  const SpeedComparison& at160 = rows[1];
  EXPECT_EQ(at160.calibration_cases, 1u); // paired with seed 1 only, not the mean of seeds 1 and 2
  EXPECT_NEAR(at160.peak_difference, 0.03, 1e-12);
  EXPECT_NEAR(at160.residual_difference, 0.0, 1e-12); // seed 1's residual is 0.58 too
  EXPECT_NEAR(at160.dilation_difference, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(at160.check_velocity, 0.05);
  EXPECT_NEAR(at160.peak_limit, 2.0 * std::sqrt(2.0) * scatter.peak, 1e-12);
  EXPECT_TRUE(at160.within());
  EXPECT_FALSE(rows[0].within()); // 0.20 above its packing at 0.01 m/s: beyond 0.1
  // Two speeds at one stress are two rows, not their mean.
  std::vector<CaseResult> speeds = cases;
  Made faster;
  faster.figure = "speed";
  faster.stress = 160e3;
  faster.seed = 1;
  faster.peak = 0.9;
  faster.set = {{"test.shear_velocity", 0.1}};
  speeds.push_back(made(faster));
  const std::vector<SpeedComparison> two = compare_speeds(speeds, scatter);
  ASSERT_EQ(two.size(), 3u);
  EXPECT_DOUBLE_EQ(two[1].check_velocity, 0.05);
  EXPECT_DOUBLE_EQ(two[2].check_velocity, 0.1);
  // Without replicates there is no scatter to judge by: never "within".
  std::vector<CaseResult> single{cases[4], cases[6]}; // 160 kPa seed 1, slow and fast
  const std::vector<SpeedComparison> unjudged = compare_speeds(single, replicate_scatter(single));
  ASSERT_EQ(unjudged.size(), 1u);
  EXPECT_EQ(unjudged[0].peak_limit, 0.0);
  EXPECT_FALSE(unjudged[0].within());
}

TEST(Claims, TheCalibrationPeakHoldsNearTheLabAndNotFarFromIt)
{
  EXPECT_EQ(claim(judge_claims(calibration(0.77), lab), 1).verdict, "holds");
  const auto far = judge_claims(calibration(1.10), lab);
  EXPECT_EQ(claim(far, 1).verdict, "does not hold");
  EXPECT_NE(claim(far, 1).findings.front().find("1.100"), std::string::npos);
  // 40 and 80 kPa at 0.8: below 0.90 beyond the scatter, but not below 0.80.
  EXPECT_EQ(claim(far, 2).verdict, "does not hold");
  EXPECT_EQ(claim(judge_claims({}, lab), 1).verdict, "not run");
  // One packing at each stress: no scatter to judge a difference by.
  std::vector<CaseResult> single;
  for (const CaseResult& c : calibration(0.77))
    if (c.value("specimen.seed") == ParameterValue(std::int64_t(1)))
      single.push_back(c);
  ASSERT_EQ(single.size(), 3u);
  EXPECT_EQ(claim(judge_claims(single, lab), 1).verdict, "not run");
  EXPECT_EQ(claim(judge_claims(single, lab), 2).verdict, "not run");
  EXPECT_TRUE(mentions_text(claim(judge_claims(single, lab), 1).findings.front(), "no replicates"));
}

TEST(Claims, APeakThatGrowsWithRollingResistanceMustGrowBeyondTheScatter)
{
  const auto sweep = [](std::vector<double> peaks, std::vector<double> residuals, std::vector<double> dilations)
  {
    std::vector<CaseResult> cases = calibration();
    const std::vector<double> mu_r{0.1, 0.5, 0.9};
    for (std::size_t k = 0; k < mu_r.size(); ++k)
    {
      Made m;
      m.figure = "8b";
      m.peak = peaks[k];
      m.residual = residuals[k];
      m.final_mm = dilations[k];
      m.set = {{"material.friction", 0.6}, {"material.rolling_friction", mu_r[k]}};
      cases.push_back(made(m));
    }
    return claim(judge_claims(cases, lab), 5);
  };
  // Single-run step limit: 2 sqrt 2 x 0.0354 = 0.1 in tau/sigma_n, 0.2 mm in dilation.
  EXPECT_EQ(sweep({0.8, 1.0, 1.2}, {0.6, 0.62, 0.61}, {0.5, 0.9, 1.3}).verdict, "holds");
  EXPECT_EQ(sweep({0.8, 0.85, 0.88}, {0.6, 0.62, 0.61}, {0.5, 0.9, 1.3}).verdict, "does not hold") << "within the scatter";
  EXPECT_EQ(sweep({1.2, 1.0, 0.8}, {0.6, 0.62, 0.61}, {0.5, 0.9, 1.3}).verdict, "does not hold") << "reversed";
  EXPECT_EQ(sweep({0.8, 1.0, 1.2}, {0.6, 0.9, 1.2}, {0.5, 0.9, 1.3}).verdict, "does not hold") << "residuals follow the peaks";
  EXPECT_EQ(claim(judge_claims(calibration(), lab), 5).verdict, "not run");
}

TEST(Claims, ASweepWithReplicatesIsReadAcrossItsValuesNotBetweenItsSeeds)
{
  // Two packings at each mu_r, 0.3 apart in the peak: their means rise by 0.25 a step, but taken
  // one run after the other the peak would fall by 0.05 from seed 2 of one value to seed 1 of the next.
  std::vector<CaseResult> cases = calibration();
  const std::vector<double> mu_r{0.1, 0.5, 0.9}, mean_peak{0.8, 1.05, 1.3};
  for (std::size_t k = 0; k < mu_r.size(); ++k)
    for (std::int64_t seed : {1, 2})
    {
      Made m;
      m.figure = "8b";
      m.seed = seed;
      m.peak = mean_peak[k] + (seed == 1 ? -0.15 : 0.15);
      m.residual = 0.6;
      m.final_mm = 0.5 + 0.4 * double(k) + (seed == 1 ? -0.1 : 0.1);
      m.set = {{"material.friction", 0.6}, {"material.rolling_friction", mu_r[k]}};
      cases.push_back(made(m));
    }
  const ClaimVerdict v = claim(judge_claims(cases, lab), 5);
  EXPECT_EQ(v.verdict, "holds") << v.findings.front();
  const auto evidence = [&](const std::string& name)
  {
    for (const auto& [key, value] : v.evidence)
      if (key == name)
        return value;
    return std::nan("");
  };
  EXPECT_NEAR(evidence("mu_r=0.5_peak"), 1.05, 1e-12) << "the mean of its two packings";
}

TEST(Claims, DenseMediumAndLooseAreToldApartByPeakAndDilation)
{
  const auto judge = [](bool swapped)
  {
    std::vector<CaseResult> cases = calibration();
    struct State
    {
      const char* name;
      double peak, residual, contraction, max_dilation, final_mm, rate;
    };
    std::vector<State> states{{"dense", 1.1, 0.7, 0.0, 1.5, 1.4, 0.4},
                              {"medium", 0.9, 0.7, 0.05, 0.8, 0.6, 0.2},
                              {"loose", 0.72, 0.7, 0.6, 0.0, -0.5, 0.05}};
    if (swapped)
      std::swap(states[0].name, states[2].name);
    for (const State& s : states)
    {
      Made m;
      m.figure = "10";
      m.case_name = s.name;
      m.peak = s.peak, m.residual = s.residual, m.contraction_mm = s.contraction, m.max_dilation_mm = s.max_dilation;
      m.final_mm = s.final_mm, m.rate = s.rate;
      cases.push_back(made(m));
    }
    return claim(judge_claims(cases, lab), 7);
  };
  EXPECT_EQ(judge(false).verdict, "holds");
  const ClaimVerdict wrong = judge(true);
  EXPECT_EQ(wrong.verdict, "does not hold");
  EXPECT_NE(wrong.findings.front().find("no: dense softens"), std::string::npos);
}

TEST(Claims, EnvelopeFitRecoversCohesionAndFrictionAngle)
{
  const double c = 8e3, phi = 35.0, t = std::tan(phi * std::numbers::pi / 180);
  const EnvelopeFit exact = fit_envelope({{40e3, c + 40e3 * t}, {80e3, c + 80e3 * t}, {160e3, c + 160e3 * t}});
  EXPECT_NEAR(exact.cohesion, c, 1e-6);
  EXPECT_NEAR(exact.friction_angle, phi, 1e-9);
  EXPECT_NEAR(exact.cohesion_error, 0.0, 1e-6);
  const EnvelopeFit noisy = fit_envelope({{40e3, c + 40e3 * t + 2e3}, {40e3, c + 40e3 * t - 2e3}, {160e3, c + 160e3 * t + 2e3},
                                          {160e3, c + 160e3 * t - 2e3}});
  EXPECT_NEAR(noisy.friction_angle, phi, 1e-9);
  EXPECT_GT(noisy.cohesion_error, 1e3);
  EXPECT_GT(noisy.friction_angle_error, 0.5);
}

TEST(Claims, FluctuationMeasuresTheWanderAboutTheRunningMean)
{
  const auto curve = [](double amplitude)
  {
    std::vector<CurvePoint> points;
    for (int k = 0; k <= 800; ++k)
    {
      CurvePoint p;
      p.shear_displacement = 1e-5 * k;
      p.normal_stress = 100e3;
      p.shear_stress = 100e3 * (0.8 + 0.01 * k / 800.0 + amplitude * std::sin(2 * std::numbers::pi * k / 10.0));
      points.push_back(p);
    }
    return points;
  };
  EXPECT_LT(stress_ratio_fluctuation(curve(0.0)), 1e-3);
  EXPECT_NEAR(stress_ratio_fluctuation(curve(0.05)), 0.05 / std::sqrt(2.0), 0.005);
}

TEST(Claims, SnapshotMeasuresReadChainDirectionAndHalfMotions)
{
  Snapshot s;
  const double tilt = 30.0 * std::numbers::pi / 180;
  s.position = {Vec3(0, 0, 0.001), Vec3(0.01, 0, 0.02)};
  s.displacement = {Vec3(0.006, 0, -0.0002), Vec3(0.001, 0, 0.0005)};
  s.contact_pair = {{0, 1}, {0, 1}};
  s.contact_normal = {Vec3(std::sin(tilt), 0, std::cos(tilt)), Vec3(-std::sin(tilt), 0, -std::cos(tilt))};
  s.normal_force = {10.0, 5.0};
  EXPECT_NEAR(major_force_direction(s), 30.0, 1e-9);
  EXPECT_EQ(loaded_contacts(s), 2u);
  const HalfMotion m = half_motion(s, 0.012);
  EXPECT_NEAR(m.lower_dx, 0.006, 1e-12);
  EXPECT_NEAR(m.upper_dz, 0.0005, 1e-12);
}

/// A snapshot of the shear at `mm` whose loaded contacts make the x-z fabric [[xx, xz], [xz, zz]]
/// (force-weighted; xx + zz = 1): `copies` times one contact along x, one along z and a pair at
/// +-45 deg, so that the strong force is the largest of their forces whatever `copies`.
Snapshot fabric_snapshot(double mm, double xx, double zz, double xz, int copies = 1)
{
  Snapshot s;
  s.stage = "shear";
  s.shear_displacement = 1e-3 * mm;
  const double r = std::sqrt(0.5);
  // Weights of x, z, (x+z)/sqrt2 and (x-z)/sqrt2: xx = a + (c + d)/2, zz = b + (c + d)/2, xz = (c - d)/2.
  const double c = std::max(0.0, 2.0 * xz) + 0.1, d = c - 2.0 * xz;
  const double a = xx - 0.5 * (c + d), b = zz - 0.5 * (c + d);
  const std::vector<std::pair<Vec3, double>> contacts{
    {Vec3(1, 0, 0), a}, {Vec3(0, 0, 1), b}, {Vec3(r, 0, r), c}, {Vec3(r, 0, -r), d}};
  for (int k = 0; k < copies; ++k)
    for (const auto& [n, f] : contacts)
    {
      s.contact_pair.push_back({0, 1});
      s.contact_normal.push_back(n);
      s.normal_force.push_back(100.0 * f);
    }
  return s;
}

/// A 160 kPa calibration run's snapshots: the fabric at 0 mm, one at 2, 4 and 6 mm, and at 8 mm
/// the same with 40 of its 200 contacts gone (so the strong force stays, the loaded contacts fall).
RunResult chains_run(PlaneFabric at0, PlaneFabric shearing)
{
  RunResult r;
  r.snapshots.push_back(fabric_snapshot(0, at0.xx, at0.zz, at0.xz, 50));
  for (double mm : {2.0, 4.0, 6.0})
    r.snapshots.push_back(fabric_snapshot(mm, shearing.xx, shearing.zz, shearing.xz, 50));
  r.snapshots.push_back(fabric_snapshot(8, shearing.xx, shearing.zz, shearing.xz, 40));
  return r;
}

TEST(Claims, ForceChainsAverageTheFabricAsATensorAndTheirChangesMustExceedTheScatter)
{
  // The fabric measure itself: a known tensor gives its direction.
  EXPECT_NEAR(major_force_direction(fabric_snapshot(0, 0.3, 0.7, 0.2)), 22.5, 1e-9);
  EXPECT_NEAR(major_direction(force_fabric(fabric_snapshot(0, 0.7, 0.3, -0.2))), -67.5, 1e-9);

  // One packing clearly vertical at 0 mm (4 deg), one nearly isotropic there, whose direction is
  // noise (35 deg): as a tensor their mean is vertical within 15 deg; the mean of the two angles
  // (19.5 deg) is not. The strong force does not change from 2-6 mm to 8 mm.
  const RunResult vertical = chains_run({0.30, 0.70, 0.03}, {0.65, 0.35, 0.12});
  const RunResult isotropic = chains_run({0.497, 0.503, 0.008}, {0.67, 0.33, 0.10});
  ASSERT_NEAR(major_force_direction(vertical.snapshots[0]), 4.3, 0.1);
  ASSERT_NEAR(major_force_direction(isotropic.snapshots[0]), 34.7, 0.1);
  const ClaimVerdict both = judge_force_chains({&vertical, &isotropic});
  EXPECT_EQ(both.verdict, "does not hold") << "the strong force does not fall";
  ASSERT_GE(both.findings.size(), 5u);
  EXPECT_EQ(both.findings[0].rfind("yes:", 0), 0u) << both.findings[0];
  EXPECT_EQ(both.findings[1].rfind("yes:", 0), 0u) << both.findings[1];
  EXPECT_EQ(both.findings[2].rfind("yes:", 0), 0u) << both.findings[2];
  EXPECT_EQ(both.findings[3].rfind("no:", 0), 0u) << both.findings[3];
  EXPECT_EQ(both.findings[4].rfind("yes:", 0), 0u) << both.findings[4];

  // A tilt inside its scatter: one packing tilts by 58 deg, the other by 18 deg the other way.
  const RunResult forward = chains_run({0.2, 0.8, 0.0}, {0.6, 0.4, 0.2});
  const RunResult back = chains_run({0.2, 0.8, 0.0}, {0.3, 0.7, -0.15});
  const ClaimVerdict scattered = judge_force_chains({&forward, &back});
  EXPECT_EQ(scattered.verdict, "does not hold");
  EXPECT_EQ(scattered.findings[2].rfind("no:", 0), 0u) << scattered.findings[2];

  // Nothing to judge without snapshots.
  const RunResult bare;
  EXPECT_EQ(judge_force_chains({&bare}).verdict, "not run");
}

TEST(Claims, DilationNeedsContractionFirstAndLessOfItAtLowStress)
{
  const auto judge = [](double contraction_40, double contraction_160, double final_40, double final_160)
  {
    std::vector<CaseResult> cases;
    for (double stress : {40e3, 160e3})
      for (std::int64_t seed : {1, 2})
      {
        Made m;
        m.stress = stress;
        m.seed = seed;
        m.peak = 0.8 + 0.01 * double(seed);
        m.contraction_mm = (stress == 40e3 ? contraction_40 : contraction_160) + 0.005 * double(seed);
        m.final_mm = (stress == 40e3 ? final_40 : final_160) + 0.02 * double(seed);
        cases.push_back(made(m));
      }
    return claim(judge_claims(cases, lab), 3).verdict;
  };
  EXPECT_EQ(judge(0.02, 0.08, 1.0, 0.5), "holds");
  EXPECT_EQ(judge(0.0, 0.08, 1.0, 0.5), "does not hold") << "no contraction at 40 kPa";
  EXPECT_EQ(judge(0.08, 0.02, 1.0, 0.5), "does not hold") << "more contraction at low stress";
  EXPECT_EQ(judge(0.02, 0.08, 0.5, 1.0), "does not hold") << "more dilation at high stress";
}

TEST(Claims, LowFrictionSweepHasNoPeakAndEqualResiduals)
{
  const auto judge = [](std::vector<double> peaks, std::vector<double> residuals)
  {
    std::vector<CaseResult> cases = calibration();
    const std::vector<double> mu_r{0.2, 0.5, 0.9};
    for (std::size_t k = 0; k < 3; ++k)
    {
      Made m;
      m.figure = "8a";
      m.peak = peaks[k];
      m.residual = residuals[k];
      m.final_mm = 0.5 + 0.05 * double(k);
      m.set = {{"material.friction", 0.2}, {"material.rolling_friction", mu_r[k]}};
      cases.push_back(made(m));
    }
    return claim(judge_claims(cases, lab), 4).verdict;
  };
  EXPECT_EQ(judge({0.62, 0.66, 0.67}, {0.6, 0.64, 0.65}), "holds");
  EXPECT_EQ(judge({0.9, 0.66, 0.67}, {0.6, 0.64, 0.65}), "does not hold") << "a peak at mu_r 0.2";
  EXPECT_EQ(judge({0.62, 0.66, 0.97}, {0.6, 0.64, 0.95}), "does not hold") << "residuals of mu_r > mu apart";
}

TEST(Claims, FrictionSweepsNeedEveryPart)
{
  const auto judge = [](double peak_at_mu_r_06_mm)
  {
    std::vector<CaseResult> cases = calibration();
    for (const auto& [figure, mu_r] : {std::pair{"9a", 0.2}, std::pair{"9b", 0.6}})
    {
      const std::vector<double> mu{0.1, 0.3, 0.6};
      for (std::size_t k = 0; k < 3; ++k)
      {
        Made m;
        m.figure = figure;
        m.peak = 0.6 + 0.3 * double(k);
        m.residual = mu_r == 0.6 ? std::vector<double>{0.4, 0.7, 0.72}[k] : std::vector<double>{0.5, 0.6, 0.62}[k];
        m.final_mm = 0.3 + 0.5 * double(k);
        m.peak_at_mm = mu_r == 0.6 ? peak_at_mu_r_06_mm : 5.0;
        m.set = {{"material.friction", mu[k]}, {"material.rolling_friction", mu_r}};
        cases.push_back(made(m));
      }
    }
    return claim(judge_claims(cases, lab), 6);
  };
  EXPECT_EQ(judge(2.0).verdict, "holds");
  const ClaimVerdict late = judge(5.0);
  EXPECT_EQ(late.verdict, "does not hold");
  EXPECT_NE(late.findings.back().find("no: mean displacement at the peak"), std::string::npos);
}

namespace
{
/// Claim 8 judged on Fig. 11 cases beside the calibration: one per (scale, amplitude of the
/// fluctuation of tau/sigma_n, final dilation in mm).
ClaimVerdict judge_scales(const std::vector<std::tuple<double, double, double>>& scales)
{
  std::vector<CaseResult> cases = calibration();
  for (const auto& [scale, amplitude, final_mm] : scales)
  {
    Made m;
    m.figure = "11";
    m.final_mm = final_mm;
    m.set = {{"specimen.scale", scale}};
    CaseResult c = made(m);
    for (int k = 0; k <= 400; ++k)
    {
      CurvePoint p;
      p.shear_displacement = 2e-5 * k;
      p.normal_stress = 160e3;
      p.shear_stress = 160e3 * (0.8 + amplitude * std::sin(k * 1.3));
      c.curve.push_back(p);
    }
    cases.push_back(std::move(c));
  }
  return claim(judge_claims(cases, lab), 8);
}
} // namespace

TEST(Claims, LargerGrainsFluctuateAndDilateMore)
{
  const auto judge = [](double amplitude_x4, double final_x4_mm)
  { return judge_scales({{3.0, 0.02, 1.0}, {4.0, amplitude_x4, final_x4_mm}}); };
  const ClaimVerdict holds = judge(0.05, 1.5);
  EXPECT_EQ(holds.verdict, "holds");
  EXPECT_NE(holds.findings.back().find("proxy: the scales run are x3, x4"), std::string::npos)
      << "no x1 case: said to be a proxy, naming the scales it had";
  EXPECT_EQ(judge(0.01, 1.5).verdict, "does not hold") << "x4 steadier than x3";
  EXPECT_EQ(judge(0.05, 1.1).verdict, "does not hold") << "dilation within the scatter";
}

TEST(Claims, WithAnUnscaledCaseX2MustDilateAsX1)
{
  const auto judge = [](double final_x2_mm)
  { return judge_scales({{1.0, 0.005, 1.0}, {2.0, 0.02, final_x2_mm}, {3.0, 0.05, 2.0}}); };
  const ClaimVerdict holds = judge(1.05);
  EXPECT_EQ(holds.verdict, "holds");
  const ClaimVerdict apart = judge(1.6);
  EXPECT_EQ(apart.verdict, "does not hold");
  EXPECT_NE(apart.findings.back().find("no: final dilation x2 1.600 mm against x1 1.000 mm"), std::string::npos)
      << apart.findings.back();
}
