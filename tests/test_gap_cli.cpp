// `shearbox gap` as a user runs it, on a small model (the quick test box, 1 mm of shear) and lab
// data that the engine made with a cohesion the diagnosis is not told: it must name cohesion,
// weigh it against a re-fit of the friction, shrink the gap on the held-out stress when re-run,
// reuse its signature the second time, and refuse bad input and an existing diagnosis.
#include "cli_process.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <regex>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox::test_support;

const fs::path quick_box = fs::path(SHEARBOX_SOURCE_DIR) / "tests/data/quick_box.toml";

const char* const candidates = R"([[candidate]]
name = "recalibration"
[[candidate.parameter]]
key = "material.friction"
off = "model"
probes = [0.15, 0.5]
lower = 0.05
upper = 0.8

[[candidate]]
name = "cohesion"
set = { "contact.cohesion" = "capillary", "material.bridge_volume_ratio" = 0.05 }
[[candidate.parameter]]
key = "material.surface_tension"
off = 0.0
probes = [10.0, 30.0]
lower = 0.0
upper = 60.0
)";

/// A lab folder made by the engine: the quick box with capillary cohesion (gamma = 35 N/m) on two
/// packing seeds the diagnosis does not use, a CSV per test in the lab's columns, two tests per
/// normal stress. One lab packing of some 180 grains is a coin toss: with seed 101 alone cohesion
/// led the re-fit by 9.1 BIC, and by 5.2 (under the margin of 6) once the spheres were numbered in
/// another order, the same physics; with 101 and 102 it led by 11.4 and 9.7 in the two orders.
void make_lab(const TempDir& dir)
{
  fs::create_directories(dir / "lab");
  for (int s : {40, 80, 160})
    for (int seed : {101, 102})
    {
      const std::string test = std::to_string(s) + "_" + std::to_string(seed);
      const std::string run = "lab_run_" + test;
      const Outcome o = run_shearbox(dir.path(), {"run", "model.toml", "--out", run, "-q", "--set",
                                                  "test.normal_stress=" + std::to_string(s) + "e3", "--set",
                                                  "specimen.seed=" + std::to_string(seed), "--set",
                                                  "contact.cohesion=capillary", "--set",
                                                  "material.bridge_volume_ratio=0.05", "--set", "material.surface_tension=35"});
      ASSERT_EQ(o.exit_code, 0) << shown(o);
      std::ifstream in(dir / run / "curves.csv");
      std::ofstream out(dir / "lab" / ("test_" + test + ".csv"));
      std::string line;
      std::getline(in, line); // shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,vertical_displacement_mm,...
      out << "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n";
      while (std::getline(in, line))
      {
        std::vector<std::string> f;
        std::stringstream row(line);
        for (std::string x; std::getline(row, x, ',');)
          f.push_back(x);
        out << f[0] << ',' << f[1] << ',' << f[3] << ',' << f[2] << '\n';
      }
    }
}

/// A lab folder of straight-line tests, one per normal stress (kPa): enough to prepare a signature.
void write_straight_lab(const fs::path& lab, const std::vector<double>& stresses)
{
  fs::create_directories(lab);
  for (double s : stresses)
  {
    std::ofstream f(lab / fmt::format("t{:g}.csv", s)); // (std::string's + here trips GCC 12's -Wrestrict)
    f << "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa\n";
    for (int i = 0; i <= 20; ++i)
      f << 0.1 * i << ',' << 0.04 * s * i << ',' << 0.01 * i << ',' << s << '\n';
  }
}

double json_number(const std::string& json, const std::string& key)
{
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\"\\s*:\\s*([-0-9.eE+]+)")))
    return std::nan("");
  return std::stod(m[1]);
}
} // namespace

TEST(GapCli, NamesTheWithheldCohesionAndShrinksTheHeldOutGap)
{
  const TempDir dir;
  {
    std::ifstream in(quick_box);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text = std::regex_replace(text, std::regex("shear_displacement = [0-9.e-]+"), "shear_displacement = 0.001");
    text = std::regex_replace(text, std::regex("snapshot_displacements = \\[[^\\]]*\\]"), "snapshot_displacements = [0.0, 0.001]");
    std::ofstream(dir / "model.toml") << text;
    std::ofstream(dir / "candidates.toml") << candidates;
  }
  make_lab(dir);
  const std::vector<std::string> args{"gap", "lab", "--model", "model.toml", "--candidates", "candidates.toml",
                                      "--cache", "cache", "--seeds", "1,2,3", "--out", "diagnosis", "-q"};
  const Outcome first = run_shearbox(dir.path(), args);
  ASSERT_EQ(first.exit_code, 0) << shown(first);
  EXPECT_TRUE(mentions(first.out, {"attributed to cohesion"})) << shown(first);
  const std::string json = read_file(dir / "diagnosis/gap.json");
  EXPECT_TRUE(mentions(json, {"\"verdict\" : \"cohesion\"", "\"features\"", "\"effects\"", "\"significant\"",
                              "\"explained_fraction\"", "\"recalibration\""}))
    << json.substr(0, 2000);
  EXPECT_TRUE(std::regex_search(json, std::regex("\"held_out_stresses_kPa\" : \\[\\s*80\\.[0-9]+\\s*\\]")))
    << "the middle stress is the check (a lab test's stress is its curve's mean, 80.0 or 80.1 here)";
  EXPECT_EQ(json_number(json, "probe_replicates"), 3.0) << "the probes ran on every seed by default";
  EXPECT_TRUE(mentions(json, {"\"signature_noise_measured\" : true", "\"change_sd\"", "\"run_sd\"", "\"signature_folder\""}));
  // The re-run is at the values fitted without 80 kPa, a prediction there.
  std::string check = json.substr(json.find("\"check_fit\""));
  check = check.substr(check.find("\"parameters\"")); // after its parameter_sd
  // The lab was made at 35 N/m. In this box of a few hundred grains the packings' features go
  // together closely (0.7 between peak and dilation), and the fit that weighs that finds 22.5 +-
  // 6.2 where one that counts them apart found 33.5 +- 6.4 (docs/gap.md): a magnitude, loosely.
  const double check_gamma = json_number(check, "material.surface_tension");
  EXPECT_GT(check_gamma, 15.0);
  EXPECT_LT(check_gamma, 50.0);
  const double before = json_number(json, "gap_before"), after = json_number(json, "gap_after");
  // (measured 0.99 -> 0.67 and 0.44 -> 0.37 in the two orders: at 80 kPa in a box this small the
  // gap itself moves with the packings, so only that it shrinks is asserted)
  EXPECT_GT(before, 0.25) << "a gap there to shrink";
  EXPECT_LT(after, before);
  const std::string verdict = json.substr(json.find("\"effects\"")); // the verdict is the first effect
  const double gamma = json_number(verdict.substr(verdict.find("\"parameters\"")), "material.surface_tension");
  EXPECT_GT(gamma, 15.0);
  EXPECT_LT(gamma, 50.0);
  EXPECT_TRUE(fs::exists(dir / "diagnosis/index.html"));

  // A re-run that warned says so in the notes: its record is what the diagnosis reads (here one
  // edited to carry a warning, so that the second pass reads it without running it again).
  const std::regex rerun_warned("The re-run at 80(\\.[0-9])? kPa warned");
  EXPECT_FALSE(std::regex_search(json, rerun_warned));
  std::size_t edited = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "diagnosis/rerun"))
    if (e.path().filename() == "status.toml" && e.path().string().find("normal_stress=80") != std::string::npos)
    {
      const std::string text = std::regex_replace(read_file(e.path()), std::regex("warnings = '[^']*'"),
                                                  "warnings = 'the densest packing stays above the target'");
      ASSERT_NE(text.find("densest"), std::string::npos) << read_file(e.path());
      std::ofstream(e.path()) << text;
      ++edited;
    }
  ASSERT_EQ(edited, 1u) << "one re-run case at the held-out 80 kPa";

  // An existing diagnosis is not replaced unasked; asked, the cached signature is reused.
  const Outcome again = run_shearbox(dir.path(), args);
  EXPECT_EQ(again.exit_code, 3) << shown(again);
  EXPECT_TRUE(mentions(again.err, {"already holds a diagnosis", "--overwrite"}));
  std::vector<std::string> overwrite = args;
  overwrite.push_back("--overwrite");
  const Outcome reused = run_shearbox(dir.path(), overwrite);
  ASSERT_EQ(reused.exit_code, 0) << shown(reused);
  EXPECT_LT(reused.seconds, 0.5 * first.seconds) << "nothing simulated again";
  const std::string reread = read_file(dir / "diagnosis/gap.json");
  EXPECT_EQ(reread.find("\"verdict\" : \"cohesion\"") != std::string::npos, true);
  EXPECT_TRUE(std::regex_search(reread, rerun_warned));
  EXPECT_TRUE(mentions(reread, {"kPa warned: the densest packing stays above the target"}));
}

TEST(GapCli, PreparedProbesRunOnTheSeedsAsked)
{
  // A lab of two straight-line tests is enough to prepare a signature (nothing is simulated).
  const TempDir dir;
  write_straight_lab(dir / "lab", {50, 100});
  std::ofstream(dir / "candidates.toml") << candidates;
  const auto prepare = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"gap", "lab", "--model", quick_box.string(), "--candidates", "candidates.toml",
                                  "--cache", "cache", "--seeds", "4,5,6", "--out", "d", "--prepare", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome o = run_shearbox(dir.path(), args);
    EXPECT_EQ(o.exit_code, 0) << shown(o);
    std::smatch m;
    const std::string out = o.out;
    EXPECT_TRUE(std::regex_search(out, m, std::regex("(cache/[0-9a-f]{16})"))) << shown(o);
    return read_file(dir / m[1].str() / "probes.toml");
  };
  const std::string all = prepare({}), first = prepare({"--probe-seeds", "1"});
  EXPECT_TRUE(mentions(all, {"seeds = [4, 5, 6]"})) << all;
  EXPECT_TRUE(mentions(first, {"seeds = [4]"})) << first;
  const Outcome zero = run_shearbox(dir.path(), {"gap", "lab", "--out", "d", "--probe-seeds", "0"});
  EXPECT_NE(zero.exit_code, 0) << "at least one seed";
}

TEST(GapCli, WhatTheLabKnowsIsTakenWithinWhatTheModelCanRun)
{
  // Tests at 1000 and 2000 kPa of a fine sand, very loose, sheared at a millimetre a minute.
  const TempDir dir;
  write_straight_lab(dir / "lab", {1000, 2000});
  std::ofstream(dir / "candidates.toml") << candidates;
  const auto prepare = [&](const std::string& dataset)
  {
    std::ofstream(dir / "lab/dataset.toml") << dataset;
    const Outcome o = run_shearbox(dir.path(), {"gap", "lab", "--model", quick_box.string(), "--candidates",
                                                "candidates.toml", "--cache", "cache", "--out", "d", "--prepare", "-q"});
    EXPECT_EQ(o.exit_code, 0) << shown(o);
    std::smatch m;
    const std::string out = o.out;
    if (!std::regex_search(out, m, std::regex("(cache/[0-9a-f]{16})")))
      return std::string();
    return read_file(dir / m[1].str() / "model.toml") + read_file(dir / m[1].str() / "baseline.toml") + o.err;
  };
  const std::string run = prepare("[specimen]\ndiameter_min = 0.1e-3\ndiameter_max = 0.3e-3\nporosity = 0.52\n"
                                  "[test]\nshear_velocity = 1.67e-5\n");
  // Grains 25 times finer than the model's: the largest up-scaling there is, not a refusal.
  EXPECT_TRUE(std::regex_search(run, std::regex("\nscale = 20\\.0 "))) << run;
  EXPECT_TRUE(std::regex_search(run, std::regex("\ngeneration_porosity = 0\\.62 "))) << "grown looser than 0.52";
  EXPECT_TRUE(std::regex_search(run, std::regex("\nshear_velocity = 0\\.05 "))) << "the model's own speed";
  EXPECT_TRUE(mentions(run, {"test.normal_stress = [1000000.0, 2000000.0]"})) << run;
  // Faster than the model the model follows the lab; faster than a shear box runs, a slip is asked about.
  const std::string fast = prepare("[test]\nshear_velocity = 0.1\n");
  EXPECT_TRUE(std::regex_search(fast, std::regex("\nshear_velocity = 0\\.1 "))) << fast;
  EXPECT_TRUE(mentions(fast, {"note: The lab sheared at 0.1 m/s (6000 mm/min), faster than the model's 0.05 m/s: the "
                              "model shears at the lab's speed; a lab's shear box runs at 10 mm/min at most"})) << fast;
  // An integer where the parameter is a real number (it aborted the program once).
  EXPECT_FALSE(prepare("[specimen]\nscale = 3\n").empty());
  // Each stress is its tests' mean to three digits: 6.25 kPa stays 6.25, replicates at 12.4 and
  // 12.6 kPa are 12.5.
  fs::remove_all(dir / "lab");
  write_straight_lab(dir / "lab", {6.25, 12.4, 12.6});
  const std::string low = prepare("");
  EXPECT_TRUE(mentions(low, {"test.normal_stress = [6250.0, 12500.0]"})) << low;
  EXPECT_FALSE(mentions(low, {"read as replicates"})) << low;
  // Replicates each within 2 % of the next, 3 % apart in all: one stress, and the report says so.
  fs::remove_all(dir / "lab");
  write_straight_lab(dir / "lab", {20.0, 20.3, 20.6, 80.0});
  const std::string chain = prepare("");
  EXPECT_TRUE(mentions(chain, {"test.normal_stress = [20300.0, 80000.0]", "note: the 3 tests at 20 to 20.6 kPa are read "
                                                                         "as replicates of one normal stress, 20.3 kPa"}))
    << chain;
}

TEST(GapCli, BadLabDataIsRefusedNamingTheProblem)
{
  const TempDir dir;
  fs::create_directories(dir / "lab");
  std::ofstream(dir / "lab/a.csv") << "shear_displacement_mm,shear_stress_kPa\n0,1\n1,2\n";
  const Outcome o = run_shearbox(dir.path(), {"gap", "lab", "--out", "d"});
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"a.csv", "no column", "normal_stress_kPa", "this file's header: shear_displacement_mm"}))
    << shown(o);
  EXPECT_FALSE(fs::exists(dir / "d")) << "a lab that cannot be used leaves no folder behind";
}

TEST(GapCli, AnOutFolderHoldingSomethingElseIsNotWrittenOver)
{
  const TempDir dir;
  write_straight_lab(dir / "lab", {40, 80, 160});
  fs::create_directories(dir / "d");
  std::ofstream(dir / "d/index.html") << "someone's report";
  const Outcome o = run_shearbox(dir.path(), {"gap", "lab", "--out", "d", "--cache", "cache"});
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"holds files that are not a diagnosis (index.html)", "--overwrite"})) << shown(o);
  EXPECT_EQ(read_file(dir / "d/index.html"), "someone's report");
  EXPECT_FALSE(fs::exists(dir / "cache")) << "nothing was prepared";
  // A preparation writes nothing there, but says now what the diagnosis after it will refuse.
  const Outcome prepared = run_shearbox(dir.path(), {"gap", "lab", "--out", "d", "--cache", "cache", "--prepare", "-q"});
  EXPECT_EQ(prepared.exit_code, 0) << shown(prepared);
  EXPECT_TRUE(mentions(prepared.err, {"warning: d holds files that are not a diagnosis (index.html); the diagnosis after "
                                      "this preparation will refuse it: give a new or empty --out"}))
    << shown(prepared);
  EXPECT_EQ(read_file(dir / "d/index.html"), "someone's report");
  // What a diagnosis itself leaves in its folder, stopped or failed, is no reason to refuse it.
  fs::create_directories(dir / "e/rerun");
  fs::create_directories(dir / "e/cache");
  std::ofstream(dir / "e/gap_40kPa.png") << "a figure drawn before gap.json was written";
  std::ofstream(dir / "e/.DS_Store") << "";
  const Outcome own = run_shearbox(dir.path(), {"gap", "lab", "--out", "e", "--cache", "e/cache", "--prepare", "-q"});
  EXPECT_EQ(own.exit_code, 0) << shown(own);
  fs::remove(dir / "d/index.html");
  const Outcome empty = run_shearbox(dir.path(), {"gap", "lab", "--out", "d", "--cache", "cache", "--prepare", "-q"});
  EXPECT_EQ(empty.exit_code, 0) << shown(empty);
  // A new --out is made only to learn that it can be, and left to the diagnosis to write.
  const Outcome fresh = run_shearbox(dir.path(), {"gap", "lab", "--out", "fresh", "--cache", "cache", "--prepare", "-q"});
  EXPECT_EQ(fresh.exit_code, 0) << shown(fresh);
  EXPECT_FALSE(fs::exists(dir / "fresh")) << "no empty folder left behind";
}
