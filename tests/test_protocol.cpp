// The direct shear protocol on small specimens: the cap servo reaches and holds the target
// stress, runs are reproducible from the seed and independent of the thread count, and bad
// time steps are refused with the stiffness that limits them.
#include "io/config.hpp"
#include "measure/curve_summary.hpp"
#include "parallel/thread_pool.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "protocol/specimen_generator.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>

using namespace shearbox;

namespace
{
/// A 20 x 20 x 24 mm box of real-size grains (about 2 100, enough for the threaded loops).
Parameters small_box(unsigned threads)
{
  Parameters p;
  p.set("box.length", 0.02);
  p.set("box.width", 0.02);
  p.set("specimen.growth_steps", std::int64_t(2000));
  p.set("test.normal_stress", 100e3);
  p.set("test.shear_displacement", 0.002);
  p.set("test.snapshot_displacements", std::vector<double>{0.0, 0.002});
  p.set("solver.threads", std::int64_t(threads));
  return p;
}
} // namespace

TEST(StressServo, MovesTheCapAgainstTheStressErrorAndClipsItsSpeed)
{
  const StressServo servo{100e3, 0.5, 0.05, 0.01};
  EXPECT_GT(servo.velocity(120e3, 1e-3, 1e7, 1e-7), 0.0); // too much stress: lift
  EXPECT_LT(servo.velocity(80e3, 1e-3, 1e7, 1e-7), 0.0);  // too little: press
  EXPECT_DOUBLE_EQ(servo.velocity(100e3, 1e-3, 1e7, 1e-7), 0.0);
  EXPECT_DOUBLE_EQ(servo.velocity(1e9, 1e-3, 1e7, 1e-7), 0.05);
  EXPECT_DOUBLE_EQ(servo.velocity(0.0, 1e-3, 0.0, 1e-7), -0.01); // no contact: approach slowly
  // In the linear range one step removes `relaxation` of the error of a cap on springs sum_k.
  const double v = servo.velocity(100.1e3, 1e-3, 1e7, 1e-7);
  EXPECT_NEAR(v * 1e-7 * 1e7 / 1e-3, 0.5 * 0.1e3, 1e-9);
}

TEST(StressServo, IntegralActionHoldsTheTargetOnARisingSpecimen)
{
  // A cap pressing a spring whose other end rises at u (a dilating specimen):
  // sigma = k (h0 + u t - z) / A. Proportional control alone lags by u k dt / (relaxation A);
  // with integral action the error goes to zero.
  const double k = 2e9, area = 3.6e-3, dt = 5e-7, u = 6e-3, target = 40e3;
  auto final_error = [&](double integral_steps)
  {
    const StressServo servo{target, 0.5, 0.05, 0.05, integral_steps};
    double z = -target * area / k, memory = 0.0, t = 0.0, error = 0.0;
    for (int n = 0; n < 20000; ++n)
    {
      const double sigma = k * (u * t - z) / area;
      error = sigma - target;
      z += servo.velocity(sigma, area, k, dt, memory) * dt;
      t += dt;
    }
    return error;
  };
  const double lag = u * k * dt / (0.5 * area);
  EXPECT_NEAR(final_error(0.0), lag, 1e-3 * lag); // the closed form of the lag
  EXPECT_GT(lag, 0.05 * target);                  // a real lag: 8 % here
  EXPECT_LT(std::abs(final_error(200.0)), 1e-6 * target);
  EXPECT_LT(std::abs(final_error(1000.0)), 1e-6 * target);
}

TEST(DirectShearProtocol, ServoReachesAndHoldsTheTargetWithinOnePercent)
{
  Parameters p; // the full box with x3 grains (about 700): quick to consolidate
  p.set("specimen.scale", 3.0);
  p.set("test.normal_stress", 100e3);
  p.set("solver.threads", std::int64_t(1));
  DirectShearProtocol test(p);
  test.generate();
  test.equilibrate();
  test.consolidate();
  EXPECT_NEAR(test.cap_stress(), 100e3, 1e3);
  // Hold: keep the servo on, as during shear, and sample the stress.
  double worst = 0.0;
  for (int n = 0; n < 50; ++n)
  {
    test.advance(100, true);
    worst = std::max(worst, std::abs(test.cap_stress() - 100e3) / 100e3);
  }
  EXPECT_LT(worst, 0.01);
  const CurvePoint c = test.measure();
  EXPECT_LT(c.unbalanced_ratio, 1e-2);
  EXPECT_GT(c.coordination_number, 3.5);
  // The default (dense) preparation gives 0.447 here (0.41 at real size: with five grains across,
  // the walls loosen a x3 packing); the band is what a seed and the engine's round-off may move.
  EXPECT_GT(c.porosity, 0.435);
  EXPECT_LT(c.porosity, 0.46);
}

TEST(DirectShearProtocol, AServoThatCannotFollowTheDilationIsWarnedAbout)
{
  // The quick box (x3, 0.05 m/s) dilates at up to about 0.3 mm per mm: a cap limited to
  // 0.002 m/s cannot follow more than 0.04, so the specimen presses against it.
  const auto run = [](double cap_limit)
  {
    Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
    p.set("test.servo_max_velocity", cap_limit);
    p.set("test.snapshot_displacements", std::vector<double>{});
    p.set("solver.threads", std::int64_t(1));
    return DirectShearProtocol(p).run();
  };
  const RunResult held = run(0.05);
  EXPECT_EQ(held.info.warnings.find("did not hold"), std::string::npos) << held.info.warnings;
  const RunResult pressed = run(0.002);
  const std::string& w = pressed.info.warnings;
  EXPECT_NE(w.find("the servo did not hold sigma_n in shear"), std::string::npos) << w;
  EXPECT_NE(w.find("test.servo_max_velocity = 0.002 m/s"), std::string::npos) << w;
  EXPECT_NE(w.find("steeper than 0.04 mm per mm"), std::string::npos) << w;
}

TEST(DirectShearProtocol, APorosityFarFromItsValueWithoutControlIsSaid)
{
  struct Messages : RunObserver
  {
    std::string all;
    void on_message(const std::string& text) override { all += text + "\n"; }
  };
  const auto run = [](double porosity, Messages& m)
  {
    Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
    p.set("specimen.porosity", porosity);
    p.set("test.shear_displacement", 2e-4);
    p.set("test.snapshot_displacements", std::vector<double>{});
    p.set("solver.threads", std::int64_t(1));
    return DirectShearProtocol(p, &m).run();
  };
  Messages far;
  const RunResult first = run(0.36, far);
  const double reached = summarize_curve(first.curve).initial_porosity;
  ASSERT_GT(reached, 0.38) << "the quick box packs looser than 0.36 at its generation friction";
  EXPECT_NE(far.all.find(fmt::format("porosity {:.4f} at shear, where specimen.porosity = 0.36", reached)), std::string::npos)
    << far.all;
  EXPECT_NE(far.all.find("porosity_control"), std::string::npos) << far.all;
  EXPECT_EQ(first.info.warnings.find("porosity"), std::string::npos) << "said, not warned: " << first.info.warnings;
  Messages near;
  (void)run(std::round(reached * 100.0) / 100.0, near); // asked about what it packs to
  EXPECT_EQ(near.all.find("at shear, where specimen.porosity"), std::string::npos) << near.all;
}

TEST(DirectShearProtocol, SameSeedSameResultForAnyThreadCount)
{
  auto positions_after = [](unsigned threads, std::int64_t seed)
  {
    Parameters p = small_box(threads);
    p.set("specimen.seed", seed);
    DirectShearProtocol test(p);
    EXPECT_EQ(test.simulation().thread_count(), threads);
    test.generate();
    test.advance(1000, true);
    return test.simulation().bodies().position;
  };
  const auto one = positions_after(1, 5);
  const auto again = positions_after(1, 5);
  const auto two = positions_after(2, 5);
  const auto three = positions_after(3, 5); // more boundaries, more particles that wait
  const auto other_seed = positions_after(1, 6);
  ASSERT_GT(one.size(), 2048u);
  EXPECT_EQ(one, again); // bit for bit
  EXPECT_EQ(one, two);   // fixed summation order: threads do not change round-off
  EXPECT_EQ(one, three);
  EXPECT_NE(one, other_seed);
}

TEST(DirectShearProtocol, AClumpSpecimenIsTheSameForAnyThreadCount)
{
  // The clumps' passes (members' own pairs, their partner and wall contacts, the bodies) are
  // split evenly over the threads; every sum keeps its order.
  auto state_after = [](unsigned threads)
  {
    Parameters p = small_box(threads);
    p.set("specimen.grain_shape", std::string("clump"));
    p.set("specimen.clump_spheres", std::int64_t(3));
    p.set("specimen.clump_aspect_ratio", 1.8);
    DirectShearProtocol test(p);
    test.generate();
    test.advance(1000, true);
    const Simulation& sim = test.simulation();
    EXPECT_TRUE(sim.has_clumps());
    EXPECT_EQ(sim.spheres().size(), 3 * sim.bodies().size());
    return std::make_pair(sim.sphere_positions(), sim.bodies().angular_momentum);
  };
  const auto one = state_after(1);
  const auto two = state_after(2);
  const auto three = state_after(3);
  ASSERT_GT(one.first.size(), 2 * ThreadPool::min_parallel);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
}

TEST(DirectShearProtocol, ASmallSpecimenSplitsItsSweepAndStaysBitIdentical)
{
  // The x3 calibration box (about 730 grains) is above the thread pool's serial threshold: its
  // sweep is split between the threads, with a larger share of waiting particles than a big one.
  auto run = [](unsigned threads)
  {
    Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) +
                               "/resources/configs/calibration_160kPa_x3.toml");
    p.set("solver.threads", std::int64_t(threads));
    DirectShearProtocol test(p);
    test.generate();
    test.advance(2000, true);
    return std::make_pair(test.simulation().bodies().position, test.simulation().bodies().spin);
  };
  const auto one = run(1);
  const auto two = run(2);
  ASSERT_GT(one.first.size(), ThreadPool::min_parallel);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

TEST(DirectShearProtocol, TooLargeATimeStepIsRefusedNamingTheStiffness)
{
  Parameters p = small_box(1);
  p.set("solver.time_step", 1e-5);
  try
  {
    DirectShearProtocol test(p);
    FAIL() << "accepted an unstable time step";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("critical time step"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("k_n"), std::string::npos);
  }
}

TEST(DirectShearProtocol, DivergingRunStopsWithADiagnosis)
{
  // Ten times the critical step (beyond 2 sqrt(m/k) for every motion): the packing blows up.
  Parameters p = small_box(1);
  DirectShearProtocol test(p);
  test.simulation().set_time_step(test.result().info.critical_time_step * 10.0);
  EXPECT_THROW(
    {
      try
      {
        test.generate();
        test.equilibrate();
      }
      catch (const SimulationError& e)
      {
        EXPECT_NE(std::string(e.what()).find("time step"), std::string::npos);
        throw;
      }
    },
    SimulationError);
}

TEST(SpecimenGenerator, SizesAreUniformByNumberOrByMass)
{
  SpecimenSpec spec;
  spec.upper = Vec3(0.06, 0.06, 0.024);
  SeededRandom random(1);
  const std::vector<double> by_number = sample_diameters(spec, random);
  spec.distribution = SizeDistribution::UniformByMass;
  const std::vector<double> by_mass = sample_diameters(spec, random);
  // Counts from the reference study's derivation: ~19 000 by number, ~25 000 by mass.
  EXPECT_NEAR(double(by_number.size()), 19180.0, 300.0);
  EXPECT_NEAR(double(by_mass.size()), 24500.0, 400.0);
  double mean = 0.0;
  for (double d : by_number)
  {
    ASSERT_GE(d, 1.2e-3);
    ASSERT_LE(d, 2.15e-3);
    mean += d / double(by_number.size());
  }
  EXPECT_NEAR(mean, 1.675e-3, 0.01e-3);
}

TEST(SpecimenGenerator, BallDistributePlacesFullSizeSpheresAndRelaxesTheirOverlaps)
{
  Parameters p; // the full box with x3 grains
  p.set("specimen.scale", 3.0);
  p.set("specimen.method", std::string("distribute"));
  p.set("solver.threads", std::int64_t(1));
  DirectShearProtocol test(p);
  // Placed regardless of overlap at full size in the box itself: the porosity is the target.
  const Simulation& sim = test.simulation();
  auto largest_overlap = [&]
  {
    double worst = 0.0;
    const auto& x = sim.bodies().position;
    const auto& r = sim.spheres().radius;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j)
        worst = std::max(worst, (r[i] + r[j] - (x[i] - x[j]).norm()) / std::min(r[i], r[j]));
    return worst;
  };
  EXPECT_GT(largest_overlap(), 0.5); // near-coincident pairs at first
  EXPECT_NEAR(test.measure().porosity, 0.41, 0.002); // the last sphere tips it over
  test.generate();
  EXPECT_LT(largest_overlap(), 0.2); // relaxing, without an explosion (check_health passed)
  test.equilibrate();
  test.consolidate();
  EXPECT_LT(largest_overlap(), 0.05);
  EXPECT_NEAR(test.cap_stress(), p.real("test.normal_stress"), 0.01 * p.real("test.normal_stress"));
  EXPECT_LT(test.measure().unbalanced_ratio, 1e-2);
}
