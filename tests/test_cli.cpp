// The `shearbox` executable as a user runs it: help, params, configuration errors and their exit
// codes, one short real run with its output files, the overwrite rule and `shearbox info`.
// Every command runs as a separate process in a fresh temporary directory.
#include "io/config.hpp"
#include "io/parameters.hpp"
#include "io/results_file.hpp"
#include "measure/curve_point.hpp"
#include "measure/curve_summary.hpp"
#include "cli_process.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox::test_support;

/// A quick box of x3 grains (seconds to run), not the teaching demo.
fs::path quick_box() { return fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "data" / "quick_box.toml"; }

/// The short real run of the brief: the quick box, 0.5 mm of shear, quick growth, one thread.
std::vector<std::string> short_run(const std::string& out_dir)
{
  return {
    "run",   quick_box().string(),     "--out",     out_dir,
    "--set", "test.shear_displacement=0.0005", "--set",     "test.snapshot_displacements=0,0.0005",
    "--set", "specimen.growth_steps=1000",     "--threads", "1",
    "-q"
  };
}

// ---------------------------------------------------------------------------------------------
// Help, version and the parameter list

TEST(CliHelp, RunHelpMentionsEveryOptionAndParameter)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "run", "--help" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(
    mentions(o.out, { "CONFIG", "--out", "--set", "--overwrite", "--threads", "--quiet" }));
  EXPECT_TRUE(mentions(o.out, { "material.rolling_friction", "Exit status" }));
  for (const shearbox::ParameterSpec& spec : shearbox::parameter_table())
    EXPECT_TRUE(mentions(o.out, { spec.key })) << spec.key;
}

TEST(CliHelp, VersionAndMissingSubcommand)
{
  const TempDir dir;
  const Outcome version = run_shearbox(dir.path(), { "--version" });
  EXPECT_EQ(version.exit_code, 0) << shown(version);
  EXPECT_TRUE(mentions(version.out, { SHEARBOX_VERSION }));
  const Outcome none = run_shearbox(dir.path(), {});
  EXPECT_NE(none.exit_code, 0) << shown(none);
  EXPECT_TRUE(mentions(none.out + none.err, { "subcommand", "--help" }));
  const Outcome unknown = run_shearbox(dir.path(), { "frobnicate" });
  EXPECT_NE(unknown.exit_code, 0) << shown(unknown);
}

TEST(CliParams, ListsEveryKeyOfTheTable)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "params" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  for (const shearbox::ParameterSpec& spec : shearbox::parameter_table())
    EXPECT_TRUE(mentions(o.out, { "| `" + spec.key + "` | " + spec.unit + " | " })) << spec.key;
}

TEST(CliParams, TheDocsPageIsTheCurrentTable)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "params" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const std::string page = read_file(fs::path(SHEARBOX_SOURCE_DIR) / "docs" / "parameters.md");
  EXPECT_NE(page.find(o.out), std::string::npos)
    << "docs/parameters.md is not the output of `shearbox params`: regenerate its table";
}

TEST(CliParams, TomlFormatParsesBackToTheDefaults)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "params", "--format", "toml" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  shearbox::Parameters back;
  ASSERT_NO_THROW(back = shearbox::parse_config(o.out, "params --format toml")) << o.out;
  EXPECT_EQ(back.values(), shearbox::Parameters().values());
  const Outcome bad = run_shearbox(dir.path(), { "params", "--format", "xml" });
  EXPECT_NE(bad.exit_code, 0) << shown(bad);
  EXPECT_TRUE(mentions(bad.err, { "xml" })) << shown(bad);
}

// ---------------------------------------------------------------------------------------------
// Configuration errors: exit before any simulation, no output directory created

TEST(CliConfigErrors, MissingConfigFileIsNamed)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "run", "absent.toml", "--out", "out" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "absent.toml", "no such file" }));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliConfigErrors, ADirectoryIsNoConfigAndAWrongCommandLineIsBadInput)
{
  const TempDir dir;
  fs::create_directories(dir / "folder.toml"); // opens as a stream and reads as an empty config
  const Outcome o = run_shearbox(dir.path(), { "run", "folder.toml", "--out", "out" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "folder.toml", "is a directory" })) << shown(o);
  EXPECT_FALSE(fs::exists(dir / "out"));
  const Outcome usage = run_shearbox(dir.path(), { "run", quick_box().string(), "--threads", "many" });
  EXPECT_EQ(usage.exit_code, 1) << shown(usage) << "exit 1 as documented, not CLI11's own codes";
}

TEST(CliConfigErrors, ABoxOfFarFinerGrainsThanItCanHoldIsRefusedBeforeTheMemoryRunsOut)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "run", quick_box().string(), "--out", "out", "--set",
                                               "specimen.diameter_min=1.2e-5", "--set", "specimen.diameter_max=2.15e-5",
                                               "--set", "specimen.scale=1" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "spheres", "specimen.scale" })) << shown(o);
  EXPECT_LT(o.seconds, 5.0);
}

TEST(CliConfigErrors, BrokenTomlNamesTheLine)
{
  const TempDir dir;
  std::ofstream(dir / "broken.toml") << "[material]\nfriction = 0.3\nrolling_friction = = 2\n";
  const Outcome o = run_shearbox(dir.path(), { "run", "broken.toml", "--out", "out" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "broken.toml:3", "TOML syntax error" }));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliConfigErrors, UnknownKeyInTheFileNamesKeyAndLine)
{
  const TempDir dir;
  std::ofstream(dir / "typo.toml") << "[material]\nfriction = 0.3\nfrictoin = 0.5\n";
  const Outcome o = run_shearbox(dir.path(), { "run", "typo.toml", "--out", "out" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "typo.toml:3", "material.frictoin", "material.friction" }));
}

TEST(CliConfigErrors, UnknownSetKeyIsNamed)
{
  const TempDir dir;
  const Outcome o =
    run_shearbox(dir.path(),
             { "run", quick_box().string(), "--out", "out", "--set", "material.bogus=1" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "material.bogus", "unknown parameter" }));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliConfigErrors, MalformedAndOutOfRangeSetAreRefused)
{
  const TempDir dir;
  const Outcome no_value =
    run_shearbox(dir.path(),
             { "run", quick_box().string(), "--out", "out", "--set", "material.friction" });
  EXPECT_EQ(no_value.exit_code, 1) << shown(no_value);
  EXPECT_TRUE(mentions(no_value.err, { "material.friction", "key=value" }));
  const Outcome range = run_shearbox(
    dir.path(),
    { "run", quick_box().string(), "--out", "out", "--set", "material.local_damping=1.5" });
  EXPECT_EQ(range.exit_code, 1) << shown(range);
  EXPECT_TRUE(mentions(range.err, { "material.local_damping", "1.5", "out of range" }));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliConfigErrors, StressInKilopascalsWarnsBeforeTheRunIsRefused)
{
  const TempDir dir;
  // The shear displacement beyond half the box makes validate() refuse the run after the unit
  // warnings are printed, so nothing is simulated.
  const Outcome o = run_shearbox(dir.path(),
                             { "run",
                               quick_box().string(),
                               "--out",
                               "out",
                               "--set",
                               "test.normal_stress=160",
                               "--set",
                               "test.shear_displacement=0.02" });
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "warning: test.normal_stress = 160", "kPa" }));
  EXPECT_TRUE(mentions(o.err, { "error: test.shear_displacement" }));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// ---------------------------------------------------------------------------------------------
// One short real run, shared by the tests below (once per process)

class CliRun : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    dir_ = new TempDir;
    first_ = run_shearbox(dir_->path(), short_run("out"));
    std::cout << "[          ] short run took " << first_.seconds << " s\n";
  }
  static void TearDownTestSuite()
  {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(first_.exit_code, 0) << shown(first_); }

  static fs::path out() { return dir_->path() / "out"; }

  static TempDir* dir_;
  static Outcome first_;
};

TempDir* CliRun::dir_ = nullptr;
Outcome CliRun::first_;

TEST_F(CliRun, WritesResultsAndCurves)
{
  EXPECT_TRUE(fs::is_regular_file(out() / "results.h5"));
  EXPECT_TRUE(fs::is_regular_file(out() / "curves.csv"));
  for (const auto& entry : fs::directory_iterator(out()))
    EXPECT_TRUE(entry.path().filename() == "results.h5" || entry.path().filename() == "curves.csv")
      << "unexpected file " << entry.path();
  EXPECT_TRUE(mentions(first_.out, { "results.h5", "particles", "complete", "peak tau" }));
  EXPECT_LT(first_.seconds, 60.0) << "the short run should take seconds";
}

TEST_F(CliRun, ResultsFileReadsBackComplete)
{
  shearbox::RunResult r;
  ASSERT_NO_THROW(r = shearbox::read_results(out() / "results.h5"));
  EXPECT_EQ(r.info.status, "complete");
  EXPECT_GT(r.info.particle_count, 0);
  EXPECT_GT(r.info.steps, 0);
  EXPECT_EQ(r.info.threads, 1);
  ASSERT_EQ(r.snapshots.size(), 2U);
  EXPECT_NEAR(r.snapshots[0].shear_displacement, 0.0, 1e-9);
  EXPECT_NEAR(r.snapshots[1].shear_displacement, 0.0005, 2e-5);
  for (const shearbox::Snapshot& s : r.snapshots)
    EXPECT_EQ(s.position.size(), static_cast<std::size_t>(r.info.particle_count));
  EXPECT_FALSE(r.curve.empty());
  // The overrides are what the file records.
  EXPECT_DOUBLE_EQ(r.parameters.real("test.shear_displacement"), 0.0005);
  EXPECT_EQ(r.parameters.real_list("test.snapshot_displacements"),
            (std::vector<double>{ 0.0, 0.0005 }));
  EXPECT_EQ(r.parameters.integer("specimen.growth_steps"), 1000);
  EXPECT_EQ(r.parameters.integer("solver.threads"), 1);
  EXPECT_DOUBLE_EQ(r.parameters.real("box.length"), 0.03); // from quick_box.toml
}

TEST_F(CliRun, CurvesCsvHasTheDocumentedHeaderAndOneRowPerShearPoint)
{
  std::ifstream csv(out() / "curves.csv");
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(
    header.rfind(
      "shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,vertical_displacement_mm", 0),
    0U)
    << header;
  const auto columns = std::count(header.begin(), header.end(), ',');
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);)
  {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << rows << ": " << line;
    EXPECT_TRUE(line.ends_with(",shear")) << "row " << rows << ": " << line;
  }
  // docs/results_format.md: the CSV holds the shear stage only, every point of it.
  const shearbox::RunResult r = shearbox::read_results(out() / "results.h5");
  const auto& stages = shearbox::stage_names();
  const auto shear = std::find(stages.begin(), stages.end(), "shear") - stages.begin();
  const auto shear_points =
    std::count_if(r.curve.begin(),
                  r.curve.end(),
                  [shear](const shearbox::CurvePoint& p) { return p.stage == shear; });
  EXPECT_GT(shear_points, 10);
  EXPECT_EQ(static_cast<std::ptrdiff_t>(rows), shear_points);
}

TEST_F(CliRun, RerunWithoutOverwriteIsRefusedAndLeavesTheFilesAlone)
{
  const std::string h5 = read_file(out() / "results.h5");
  const std::string csv = read_file(out() / "curves.csv");
  const Outcome o = run_shearbox(dir_->path(), short_run("out"));
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "results.h5", "already exists", "--overwrite" }));
  EXPECT_EQ(read_file(out() / "results.h5"), h5) << "results.h5 changed";
  EXPECT_EQ(read_file(out() / "curves.csv"), csv) << "curves.csv changed";
  EXPECT_LT(o.seconds, 5.0) << "the existing file must be detected before simulating";
}

TEST_F(CliRun, OneRunAtATimeIntoAFolder)
{
  fs::create_directories(dir_->path() / "busy");
  const int held = ::open((dir_->path() / "busy" / "run.lock").c_str(), O_RDWR | O_CREAT, 0644); // as a running run holds it
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const Outcome o = run_shearbox(dir_->path(), short_run("busy"));
  ::close(held);
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "another shearbox run is writing into" })) << shown(o);
  EXPECT_FALSE(fs::exists(dir_->path() / "busy" / "results.h5"));
  EXPECT_LT(o.seconds, 5.0) << "refused before simulating";
}

TEST_F(CliRun, RerunWithOverwriteReplacesTheFiles)
{
  // Works on a copy, so the other tests keep the first run's files.
  fs::copy(out(), dir_->path() / "copy", fs::copy_options::recursive);
  std::ofstream(dir_->path() / "copy" / "curves.csv") << "stale\n";
  std::vector<std::string> args = short_run("copy");
  args.push_back("--overwrite");
  const Outcome o = run_shearbox(dir_->path(), args);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_EQ(shearbox::read_results(dir_->path() / "copy" / "results.h5").info.status, "complete");
  EXPECT_EQ(read_file(dir_->path() / "copy" / "curves.csv").rfind("shear_displacement_mm,", 0), 0U);
}

TEST_F(CliRun, AnOverwriteThatIsRefusedKeepsTheCheckpointItWouldReplace)
{
  fs::create_directories(dir_->path() / "kept");
  fs::copy_file(out() / "results.h5", dir_->path() / "kept" / "checkpoint.h5"); // stands in for one
  const std::string before = read_file(dir_->path() / "kept" / "checkpoint.h5");
  std::vector<std::string> args = short_run("kept");
  args.insert(args.end(), { "--overwrite", "--set", "solver.time_step=1e-3" }); // far above the critical step
  const Outcome o = run_shearbox(dir_->path(), args);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "critical time step" })) << shown(o);
  ASSERT_TRUE(fs::exists(dir_->path() / "kept" / "checkpoint.h5")) << "a run that never started deleted it";
  EXPECT_EQ(read_file(dir_->path() / "kept" / "checkpoint.h5"), before);
}

TEST_F(CliRun, InfoJsonCarriesTheCurveFeaturesAndEveryParameter)
{
  const shearbox::RunResult r = shearbox::read_results(out() / "results.h5");
  const Outcome o = run_shearbox(dir_->path(), { "info", "--json", "out/results.h5" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  ASSERT_EQ(o.out.front(), '{');
  auto number_after = [&](const std::string& key)
  {
    const std::size_t at = o.out.find("\"" + key + "\" : ");
    EXPECT_NE(at, std::string::npos) << key;
    return at == std::string::npos ? -1.0 : std::strtod(o.out.c_str() + at + key.size() + 5, nullptr);
  };
  const shearbox::CurveSummary s = shearbox::summarize_curve(r.curve);
  EXPECT_DOUBLE_EQ(number_after("peak_shear_stress_Pa"), s.peak_shear_stress);
  EXPECT_DOUBLE_EQ(number_after("max_dilation_rate"), s.max_dilation_rate);
  EXPECT_DOUBLE_EQ(number_after("particles"), double(r.info.particle_count));
  for (const shearbox::ParameterSpec& spec : shearbox::parameter_table())
    EXPECT_TRUE(mentions(o.out, { "\"" + spec.key + "\" : " })) << spec.key;
  EXPECT_TRUE(mentions(o.out, { "\"status\" : \"complete\"" }));
}

TEST_F(CliRun, InfoPrintsThePeakAndTheParticleCount)
{
  const shearbox::RunResult r = shearbox::read_results(out() / "results.h5");
  const Outcome o = run_shearbox(dir_->path(), { "info", "out/results.h5" });
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(
    o.out, { "peak", "complete", std::to_string(r.info.particle_count), "snapshots         2" }));
  const Outcome all = run_shearbox(dir_->path(), { "info", "--all", "out/results.h5" });
  ASSERT_EQ(all.exit_code, 0) << shown(all);
  for (const shearbox::ParameterSpec& spec : shearbox::parameter_table())
    EXPECT_TRUE(mentions(all.out, { spec.key })) << spec.key;
}

// ---------------------------------------------------------------------------------------------
// shearbox info on something that is not a results file

TEST(CliInfo, TextFileIsRefusedClearly)
{
  const TempDir dir;
  std::ofstream(dir / "notes.txt") << "not a results file\n";
  const Outcome o = run_shearbox(dir.path(), { "info", "notes.txt" });
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "notes.txt", "not an HDF5 file" }));
  EXPECT_EQ(o.err.find("HDF5-DIAG"), std::string::npos) << "library noise:\n" << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
}

TEST(CliInfo, MissingFileIsRefusedClearly)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "info", "absent.h5" });
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "absent.h5", "no such file" }));
  EXPECT_EQ(o.err.find("HDF5-DIAG"), std::string::npos) << "library noise:\n" << o.err;
}

TEST(CliInfo, AFileWithABadChecksumIsRefusedWithoutTheLibrarysNoiseAtExit)
{
  // One bit of an object header's checksum flipped: HDF5 1.10 refuses the file, then loops
  // closing itself at exit ("infinite loop closing library" and a screenful of letters).
  const TempDir dir;
  const fs::path damaged = dir / "damaged.h5";
  fs::copy_file(fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "data" / "demo_results.h5", damaged);
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(122);
    const char byte = static_cast<char>(f.get());
    f.seekp(122);
    f.put(static_cast<char>(byte ^ 0x04));
  }
  const Outcome o = run_shearbox(dir.path(), { "info", "damaged.h5" });
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "damaged.h5", "checksum" })) << o.err;
  EXPECT_EQ(o.err.find("infinite loop"), std::string::npos) << "library noise:\n" << o.err;
  EXPECT_EQ(o.err.find("HDF5-DIAG"), std::string::npos) << "library noise:\n" << o.err;
}

TEST(CliInfo, DirectoryIsRefusedClearly)
{
  const TempDir dir;
  const Outcome o = run_shearbox(dir.path(), { "info", "." });
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, { "error:" }));
  EXPECT_EQ(o.err.find("HDF5-DIAG"), std::string::npos) << "library noise:\n" << o.err;
}
} // namespace
