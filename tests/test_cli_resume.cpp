// `shearbox run --resume` as a user meets it: a run killed with SIGKILL at a random moment and
// continued gives curves.csv and snapshots byte-identical to a run that never stopped; a
// checkpoint of another configuration, or none at all, is refused with the reason; an unfinished
// run's checkpoint is not silently replaced by a new run.
#include "cli_process.hpp"
#include "io/results_file.hpp"

#include <gtest/gtest.h>

#include <random>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox::test_support;

std::vector<std::string> demo_run(const std::string& out, std::vector<std::string> extra = {})
{
  std::vector<std::string> args{
    "run", (fs::path(SHEARBOX_SOURCE_DIR) / "tests/data/quick_box.toml").string(), "--out", out,
    "--set", "test.shear_displacement=0.003", "--set", "test.snapshot_displacements=0,0.001,0.003",
    "--set", "output.checkpoint_interval=0.2", "-q"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void expect_same_snapshots(const fs::path& a, const fs::path& b)
{
  const shearbox::RunResult x = shearbox::read_results(a), y = shearbox::read_results(b);
  ASSERT_EQ(x.snapshots.size(), y.snapshots.size());
  for (std::size_t k = 0; k < x.snapshots.size(); ++k)
  {
    EXPECT_EQ(x.snapshots[k].position, y.snapshots[k].position);
    EXPECT_EQ(x.snapshots[k].velocity, y.snapshots[k].velocity);
    EXPECT_EQ(x.snapshots[k].contact_pair, y.snapshots[k].contact_pair);
    EXPECT_EQ(x.snapshots[k].shear_force, y.snapshots[k].shear_force);
    EXPECT_EQ(x.snapshots[k].wall_normal_force, y.snapshots[k].wall_normal_force);
  }
  EXPECT_EQ(x.info.steps, y.info.steps);
}
} // namespace

TEST(CliResume, ARunKilledAtARandomMomentContinuesBitIdentically)
{
  const TempDir dir;
  const Outcome whole = run_shearbox(dir.path(), demo_run("whole", {"-j", "1"}));
  ASSERT_EQ(whole.exit_code, 0) << shown(whole);
  EXPECT_FALSE(fs::exists(dir / "whole/checkpoint.h5")); // a finished run leaves none

  // Kill somewhere in the middle; if the kill came before the first checkpoint or after the end,
  // try another moment.
  std::mt19937 random(std::random_device{}());
  bool killed_with_checkpoint = false;
  for (int attempt = 0; attempt < 6 && !killed_with_checkpoint; ++attempt)
  {
    fs::remove_all(dir / "killed");
    const double delay = std::uniform_real_distribution<double>(0.25, 0.8)(random) * whole.seconds;
    const Outcome k = run_shearbox(dir.path(), demo_run("killed", {"-j", "1"}),
                                   "timeout -s KILL " + std::to_string(delay) + " ");
    killed_with_checkpoint = k.exit_code == 137 && fs::exists(dir / "killed/checkpoint.h5");
  }
  ASSERT_TRUE(killed_with_checkpoint);
  EXPECT_FALSE(fs::exists(dir / "killed/results.h5"));

  // `info` on the checkpoint shows what was recorded and how to continue (not "not a results file").
  const Outcome info = run_shearbox(dir.path(), {"info", "killed/checkpoint.h5"});
  EXPECT_EQ(info.exit_code, 0) << shown(info);
  EXPECT_TRUE(mentions(info.out, {"CHECKPOINT", "--out killed --resume", "particles", "curve points"})) << shown(info);

  // A new run must not silently replace the unfinished one.
  const Outcome fresh = run_shearbox(dir.path(), demo_run("killed"));
  EXPECT_EQ(fresh.exit_code, 3) << shown(fresh);
  EXPECT_TRUE(mentions(fresh.err, {"checkpoint", "--resume", "--overwrite"}));
  // Nor may another configuration continue it.
  const Outcome other = run_shearbox(
    dir.path(), demo_run("killed", {"--resume", "--set", "material.friction=0.5"}));
  EXPECT_EQ(other.exit_code, 1) << shown(other);
  EXPECT_TRUE(mentions(other.err, {"another configuration", "material.friction: 0.3 -> 0.5"}));

  // Another thread count is allowed (this box is below the size the sweep is split at; a larger
  // run continued on two threads is CheckpointTest.ARunOfTwoThousandGrains...).
  const Outcome resumed = run_shearbox(dir.path(), demo_run("killed", {"--resume", "-j", "2"}));
  ASSERT_EQ(resumed.exit_code, 0) << shown(resumed);
  EXPECT_TRUE(mentions(resumed.err, {"continuing from"}));
  EXPECT_EQ(read_file(dir / "whole/curves.csv"), read_file(dir / "killed/curves.csv"));
  expect_same_snapshots(dir / "whole/results.h5", dir / "killed/results.h5");
  EXPECT_FALSE(fs::exists(dir / "killed/checkpoint.h5"));
}

TEST(CliResume, NothingToResumeIsExplained)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), demo_run("nothing", {"--resume"}));
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"no checkpoint to resume"}));
}
