// `shearbox gap` as a user runs it, on a small model (the quick test box, 1 mm of shear) and lab
// data that the engine made with a cohesion the diagnosis is not told: it must name cohesion,
// weigh it against a re-fit of the friction, shrink the gap on the held-out stress when re-run,
// reuse its signature the second time, and refuse bad input and an existing diagnosis.
#include "cli_process.hpp"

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
upper = 40.0
)";

/// A lab folder made by the engine: the quick box with capillary cohesion (gamma = 25 N/m) on a
/// packing seed the diagnosis does not use, one CSV per normal stress in the lab's columns.
void make_lab(const TempDir& dir)
{
  fs::create_directories(dir / "lab");
  for (int s : {40, 80, 160})
  {
    const std::string run = "lab_run_" + std::to_string(s);
    const Outcome o = run_shearbox(dir.path(), {"run", "model.toml", "--out", run, "-q", "--set",
                                                "test.normal_stress=" + std::to_string(s) + "e3", "--set",
                                                "specimen.seed=101", "--set", "contact.cohesion=capillary", "--set",
                                                "material.bridge_volume_ratio=0.05", "--set", "material.surface_tension=25"});
    ASSERT_EQ(o.exit_code, 0) << shown(o);
    std::ifstream in(dir / run / "curves.csv");
    std::ofstream out(dir / "lab" / ("test_" + std::to_string(s) + ".csv"));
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
                                      "--cache", "cache", "--seeds", "1,2", "--out", "diagnosis", "-q"};
  const Outcome first = run_shearbox(dir.path(), args);
  ASSERT_EQ(first.exit_code, 0) << shown(first);
  EXPECT_TRUE(mentions(first.out, {"attributed to cohesion"})) << shown(first);
  const std::string json = read_file(dir / "diagnosis/gap.json");
  EXPECT_TRUE(mentions(json, {"\"verdict\" : \"cohesion\"", "\"features\"", "\"effects\"", "\"significant\"",
                              "\"explained_fraction\"", "\"recalibration\""}))
    << json.substr(0, 2000);
  EXPECT_TRUE(std::regex_search(json, std::regex("\"held_out_stresses_kPa\" : \\[\\s*80\\.0\\s*\\]")))
    << "the middle stress is the check";
  const double before = json_number(json, "gap_before"), after = json_number(json, "gap_after");
  EXPECT_GT(before, 1.5) << "a gap there to shrink";
  EXPECT_LT(after, 0.6 * before);
  const double gamma = json_number(json.substr(json.find("\"parameters\"")), "material.surface_tension");
  EXPECT_GT(gamma, 15.0);
  EXPECT_LT(gamma, 40.0);
  EXPECT_TRUE(fs::exists(dir / "diagnosis/index.html"));

  // An existing diagnosis is not replaced unasked; asked, the cached signature is reused.
  const Outcome again = run_shearbox(dir.path(), args);
  EXPECT_EQ(again.exit_code, 3) << shown(again);
  EXPECT_TRUE(mentions(again.err, {"already holds a diagnosis", "--overwrite"}));
  std::vector<std::string> overwrite = args;
  overwrite.push_back("--overwrite");
  const Outcome reused = run_shearbox(dir.path(), overwrite);
  ASSERT_EQ(reused.exit_code, 0) << shown(reused);
  EXPECT_LT(reused.seconds, 0.5 * first.seconds) << "nothing simulated again";
  EXPECT_EQ(read_file(dir / "diagnosis/gap.json").find("\"verdict\" : \"cohesion\"") != std::string::npos, true);
}

TEST(GapCli, BadLabDataIsRefusedNamingTheProblem)
{
  const TempDir dir;
  fs::create_directories(dir / "lab");
  std::ofstream(dir / "lab/a.csv") << "shear_displacement_mm,shear_stress_kPa\n0,1\n1,2\n";
  const Outcome o = run_shearbox(dir.path(), {"gap", "lab", "--out", "d"});
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"a.csv", "no column", "normal_stress_kPa"})) << shown(o);
  EXPECT_FALSE(fs::exists(dir / "d/gap.json"));
}
