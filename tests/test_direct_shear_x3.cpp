// The whole direct shear test, end to end through the real command-line program: the 160 kPa
// calibration with x3 up-scaled grains (about 700 spheres), generation to 8 mm of shear, on a
// medium-dense specimen (pressed at particle friction 0.15 and rolling resistance 0.25, seed 2),
// the state that contracts and then dilates. The config's own dense specimen dilates from the
// start, as the reference says of dense specimens. With five grains over the height the state is
// a noisy function of the preparation and the seed; docs/validation_runs.md compares states, seeds
// and scales.
#include "io/results_file.hpp"
#include "measure/curve_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace shearbox;
namespace fs = std::filesystem;

// One test, so that CTest (one process per test) runs the three-minute simulation only once.
TEST(UpscaledCalibration, MediumDenseSpecimenContractsThenDilates)
{
  const fs::path dir = fs::temp_directory_path() / ("shearbox_x3_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string command = std::string(SHEARBOX_BINARY) + " run " + SHEARBOX_SOURCE_DIR +
                              "/resources/configs/calibration_160kPa_x3.toml"
                              " --set specimen.generation_friction=0.15"
                              " --set specimen.generation_rolling_friction=0.25"
                              " --set specimen.seed=2 --out " +
                              dir.string() + " -q -j 1 > " + (dir / "log.txt").string() + " 2>&1";
  const int exit_status = std::system(command.c_str());
  ASSERT_EQ(exit_status, 0) << std::ifstream(dir / "log.txt").rdbuf();
  const RunResult result = read_results(dir / "results.h5");
  std::vector<const CurvePoint*> shear;
  for (const CurvePoint& c : result.curve)
    if (c.stage == 3)
      shear.push_back(&c);

  EXPECT_EQ(result.info.status, "complete");
  EXPECT_GT(result.info.particle_count, 600);
  EXPECT_TRUE(fs::exists(dir / "curves.csv"));
  ASSERT_EQ(result.snapshots.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
  {
    EXPECT_NEAR(result.snapshots[k].shear_displacement, 0.002 * double(k), 1e-6);
    EXPECT_GT(result.snapshots[k].contact_pair.size(), result.info.particle_count); // a packing
  }
  // The last step may pass 8 mm by less than one step of the lower box (0.01 m/s x dt).
  EXPECT_NEAR(shear.back()->shear_displacement, 0.008, 0.01 * result.info.time_step);

  // The servo holds the normal stress during shear: every recorded point within 3 %, the mean
  // within 1 %.
  for (const CurvePoint* c : shear)
    EXPECT_NEAR(c->normal_stress, 160e3, 0.03 * 160e3) << "at " << c->shear_displacement * 1e3 << " mm";
  const CurveSummary s = summarize_curve(result.curve);
  EXPECT_NEAR(s.mean_normal_stress, 160e3, 0.01 * 160e3);

  // A peak stress ratio of a sand, then softening.
  std::cout << "peak tau/sigma_n " << s.peak_stress_ratio << " at " << s.peak_displacement * 1e3
            << " mm, residual " << s.residual_stress_ratio << ", max contraction "
            << s.max_contraction * 1e3 << " mm at " << s.max_contraction_displacement * 1e3
            << " mm, max dilation " << s.max_dilation * 1e3 << " mm\n";
  EXPECT_GT(s.peak_stress_ratio, 0.4);
  EXPECT_LT(s.peak_stress_ratio, 1.0);
  EXPECT_LT(s.residual_shear_stress, s.peak_shear_stress);

  // Contraction, then dilation: the cap first sinks (lowest point within the first 2 mm at least
  // 0.02 mm below where shear started), then rises at least 0.1 mm above that lowest point.
  double lowest = 0.0, lowest_at = 0.0;
  for (const CurvePoint* c : shear)
    if (c->shear_displacement <= 0.002 && c->vertical_displacement < lowest)
    {
      lowest = c->vertical_displacement;
      lowest_at = c->shear_displacement;
    }
  double highest_after = lowest;
  for (const CurvePoint* c : shear)
    if (c->shear_displacement > lowest_at)
      highest_after = std::max(highest_after, c->vertical_displacement);
  std::cout << "lowest cap " << lowest * 1e3 << " mm at " << lowest_at * 1e3 << " mm, then up to "
            << highest_after * 1e3 << " mm\n";
  EXPECT_LT(lowest, -0.02e-3);
  EXPECT_GT(highest_after - lowest, 0.1e-3);

  // The two measures of the shear force (upper box, lower box reaction) agree on average.
  double upper = 0, lower = 0;
  for (const CurvePoint* c : shear)
  {
    upper += c->shear_stress;
    lower += c->lower_box_shear_stress;
  }
  EXPECT_NEAR(lower / upper, 1.0, 0.1);

  // `shearbox info` summarizes it.
  const fs::path out = dir / "info.txt";
  const std::string info_command =
    std::string(SHEARBOX_BINARY) + " info " + (dir / "results.h5").string() + " > " + out.string();
  ASSERT_EQ(std::system(info_command.c_str()), 0);
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  EXPECT_NE(text.str().find("peak"), std::string::npos);
  EXPECT_NE(text.str().find("complete"), std::string::npos);
  fs::remove_all(dir);
}
