// The porosity control (specimen.porosity_control = "friction"): the generation friction is
// lowered while the specimen is held at sigma_n until its porosity is within the tolerance of
// the target; it says so when the target cannot be reached (too dense a start, too dense a
// target), and a run stopped in the middle of the search continues bit for bit.
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "protocol/direct_shear_protocol.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace shearbox;
namespace fs = std::filesystem;

namespace
{
class MessageLog : public RunObserver
{
public:
  void on_message(const std::string& text) override { messages.push_back(text); }
  bool stop_requested() override { return stop; }
  [[nodiscard]] bool said(const std::string& part) const
  {
    for (const std::string& m : messages)
      if (m.find(part) != std::string::npos)
        return true;
    return false;
  }
  std::vector<std::string> messages;
  bool stop = false;
};

Parameters controlled(const std::string& config, double target, double start_friction)
{
  Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + config);
  p.set("specimen.porosity_control", std::string("friction"));
  p.set("specimen.porosity", target);
  p.set("specimen.generation_friction", start_friction);
  p.set("specimen.generation_rolling_friction", 0.25);
  p.set("test.snapshot_displacements", std::vector<double>{});
  p.set("solver.threads", std::int64_t(1));
  return p;
}

/// The porosity at the end of consolidation, where shearing would start.
double consolidated_porosity(DirectShearProtocol& test)
{
  const RunResult r = test.run(RunLimit{Stage::Consolidation, std::nullopt});
  EXPECT_EQ(r.info.status, "paused: after consolidation");
  return r.curve.back().porosity;
}
} // namespace

// About 670 grains (the x3 calibration box), where the porosity falls smoothly with the friction.
TEST(PorosityControl, ReachesTheTargetWithinTheToleranceByLoweringTheFriction)
{
  Parameters p = controlled("/resources/configs/calibration_160kPa_x3.toml", 0.46, 0.3);
  MessageLog log;
  DirectShearProtocol test(p, &log);
  const double n = consolidated_porosity(test);
  EXPECT_NEAR(n, 0.46, 0.005);
  // It had to search: the first packing at 0.3 is looser than 0.475.
  EXPECT_GE(test.progress().porosity_trials, 2);
  EXPECT_LT(test.progress().generation_friction, 0.3);
  EXPECT_GT(test.progress().generation_friction, 0.0);
  EXPECT_TRUE(log.said("reached at generation friction")) << log.messages.back();
  EXPECT_FALSE(log.said("warning"));
  EXPECT_EQ(test.checkpoint().result.info.warnings, "");
}

TEST(PorosityControl, AClumpSpecimenReachesItsTargetToo)
{
  // Clumps pack denser than spheres (0.40 at the default generation friction in this box): from a
  // loose start the search comes down to 0.43 with the clumps' union volume behind the porosity.
  Parameters p = controlled("/tests/data/quick_box.toml", 0.43, 0.3);
  p.set("specimen.scale", 2.0);
  p.set("specimen.grain_shape", std::string("clump"));
  MessageLog log;
  DirectShearProtocol test(p, &log);
  ASSERT_TRUE(test.simulation().has_clumps());
  const double n = consolidated_porosity(test);
  EXPECT_NEAR(n, 0.43, 0.005);
  EXPECT_GE(test.progress().porosity_trials, 2);
  EXPECT_TRUE(log.said("reached at generation friction")) << log.messages.back();
}

TEST(PorosityControl, AStartAlreadyDenserThanTheTargetIsReported)
{
  // The quick box packs at about 0.46 at zero friction: 0.52 lies looser than any packing it makes.
  Parameters p = controlled("/tests/data/quick_box.toml", 0.52, 0.0);
  p.set("specimen.generation_porosity", 0.6);
  MessageLog log;
  DirectShearProtocol test(p, &log);
  const RunResult r = test.run(RunLimit{Stage::Consolidation, std::nullopt});
  EXPECT_LT(r.curve.back().porosity, 0.515);
  EXPECT_EQ(test.progress().porosity_trials, 1);
  EXPECT_TRUE(log.said("warning: porosity")) << (log.messages.empty() ? "" : log.messages.back());
  EXPECT_TRUE(log.said("already too dense"));
  // The results keep it, and so does a checkpoint, for a run continued from it.
  EXPECT_EQ(r.info.warnings.rfind("porosity ", 0), 0u) << r.info.warnings;
  EXPECT_NE(r.info.warnings.find("already too dense"), std::string::npos);
  std::random_device random;
  const fs::path path = fs::temp_directory_path() / ("shearbox_warned_" + std::to_string(random()) + ".h5");
  write_checkpoint(path, test.checkpoint());
  RunCheckpoint saved = read_checkpoint(path);
  fs::remove(path);
  EXPECT_EQ(saved.result.info.warnings, r.info.warnings);
  EXPECT_EQ(DirectShearProtocol(std::move(saved)).checkpoint().result.info.warnings, r.info.warnings);
}

TEST(PorosityControl, ATargetDenserThanZeroFrictionPacksEndsThereAndSaysSo)
{
  Parameters p = controlled("/tests/data/quick_box.toml", 0.40, 0.4);
  MessageLog log;
  DirectShearProtocol test(p, &log);
  const double n = consolidated_porosity(test);
  EXPECT_GT(n, 0.405);
  EXPECT_EQ(test.progress().generation_friction, 0.0);
  EXPECT_TRUE(log.said("densest this preparation reaches")) << log.messages.back();
}

TEST(PorosityControl, ARunStoppedDuringTheSearchContinuesBitForBit)
{
  std::random_device random;
  const fs::path dir = fs::temp_directory_path() / ("shearbox_porosity_" + std::to_string(random()));
  fs::create_directories(dir);
  Parameters p = controlled("/tests/data/quick_box.toml", 0.47, 0.4);
  p.set("test.shear_displacement", 0.0003);
  DirectShearProtocol whole(p);
  const RunResult reference = whole.run();
  ASSERT_EQ(reference.info.status, "complete");
  ASSERT_GE(whole.progress().porosity_trials, 3);

  // Stop once the friction has been lowered twice, in the middle of the search.
  MessageLog stopper;
  DirectShearProtocol first(p, &stopper);
  first.set_chunk_callback([&](const DirectShearProtocol& t)
                           { stopper.stop = t.progress().porosity_trials == 2; });
  first.run();
  ASSERT_EQ(first.progress().stage, Stage::Equilibration);
  ASSERT_EQ(first.progress().porosity_trials, 2);
  const fs::path file = dir / "checkpoint.h5";
  write_checkpoint(file, first.checkpoint());
  DirectShearProtocol continued(read_checkpoint(file));
  const RunResult r = continued.run();
  EXPECT_EQ(continued.progress().porosity_trials, whole.progress().porosity_trials);
  EXPECT_EQ(continued.progress().generation_friction, whole.progress().generation_friction);
  ASSERT_EQ(r.curve.size(), reference.curve.size());
  for (std::size_t k = 0; k < r.curve.size(); ++k)
  {
    ASSERT_EQ(r.curve[k].porosity, reference.curve[k].porosity) << k;
    ASSERT_EQ(r.curve[k].shear_stress, reference.curve[k].shear_stress) << k;
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}
