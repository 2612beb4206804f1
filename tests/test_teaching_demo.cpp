// The teaching demo (resources/configs/demo.toml) as a student runs it: real-size grains in the
// smallest box the box-to-grain rule allows, and a curve a sand would give: tau/sigma_n of a
// medium-dense sand (0.7 to 1.1), a specimen that dilates, the normal stress held.
#include "cli_process.hpp"
#include "io/results_file.hpp"
#include "measure/curve_summary.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox::test_support;
} // namespace

TEST(TeachingDemo, GivesTheCurveOfAMediumDenseSand)
{
  const TempDir dir;
  const Outcome o = run_shearbox(
    dir.path(), {"run", (fs::path(SHEARBOX_SOURCE_DIR) / "resources/configs/demo.toml").string(),
                 "--out", "demo", "-q"});
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const shearbox::RunResult r = shearbox::read_results(dir / "demo/results.h5");
  const shearbox::CurveSummary s = shearbox::summarize_curve(r.curve);
  std::cout << "demo: " << r.info.particle_count << " particles, " << r.info.wall_seconds
            << " s on " << r.info.threads << " threads; peak tau/sigma_n " << s.peak_stress_ratio
            << " at " << s.peak_displacement * 1e3 << " mm, residual " << s.residual_stress_ratio
            << ", dilation " << s.max_dilation * 1e3 << " mm, mean sigma_n "
            << s.mean_normal_stress / 1e3 << " kPa\n";
  EXPECT_EQ(r.info.status, "complete");
  EXPECT_GT(r.info.particle_count, 1000);
  EXPECT_GT(s.peak_stress_ratio, 0.7);
  EXPECT_LT(s.peak_stress_ratio, 1.1);
  EXPECT_GT(s.max_dilation, 0.05e-3);
  EXPECT_NEAR(s.mean_normal_stress, 160e3, 0.01 * 160e3);
  EXPECT_EQ(r.snapshots.size(), 6u);
}
