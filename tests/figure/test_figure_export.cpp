// `shearbox figure` as a user runs it on a cluster node: DISPLAY unset, no X server. Each kind is
// rendered from a small fixed results file (tests/data/demo_results.h5, of tests/data/quick_box.toml; for
// clumps tests/data/clump_results.h5, the demo's grains as two-sphere clumps in a 12 mm box) and
// compared with a baseline; two runs given as replicates are drawn as a band under their mean; a
// synthetic file checks that chain width is proportional to force;
// bad requests get a clear message and a non-zero exit.
#include "cli_process.hpp"
#include "image_compare.hpp"
#include "io/curves_csv.hpp"
#include "io/results_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox;
using namespace shearbox::test_support;

const std::string headless = "env -u DISPLAY -u WAYLAND_DISPLAY";

fs::path fixture(const char* name = "demo_results.h5")
{
  return fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "data" / name;
}
fs::path baseline(const std::string& name)
{
  return fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "figure" / "baselines" / (name + ".png");
}
fs::path output_dir() { return fs::path(SHEARBOX_FIGURE_OUTPUT_DIR); }

/// Renders `args` into the build tree (kept for people to look at) and returns its path.
fs::path render(const std::string& name, std::vector<std::string> args, const fs::path& results = fixture())
{
  const fs::path rendered = output_dir() / "rendered" / (name + ".png");
  fs::create_directories(rendered.parent_path());
  args.insert(args.begin(), {"figure", results.string()});
  for (const char* a : {"--overwrite", "--size", "800x500", "--out"})
    args.emplace_back(a);
  args.push_back(rendered.string());
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(), args, headless);
  EXPECT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(o.out, {"wrote", "OSMesa"})) << shown(o);
  return rendered;
}

void expect_matches(const std::string& name, const std::vector<std::string>& args, double min_ink,
                    const fs::path& results = fixture())
{
  const fs::path rendered = render(name, args, results);
  const Picture picture = load_png(rendered);
  ASSERT_TRUE(picture.image) << rendered;
  EXPECT_EQ(picture.width, 800);
  EXPECT_EQ(picture.height, 500);
  EXPECT_GT(picture.ink_fraction(), min_ink) << "picture nearly blank: " << rendered;
  EXPECT_LT(picture.ink_fraction(), 0.9) << "picture nearly all ink: " << rendered;
  EXPECT_TRUE(matches_baseline(rendered, baseline(name), output_dir() / "new_baselines"));
}

TEST(FigureExport, ForceChainsMatchBaseline)
{
  expect_matches("force_chains", {"--kind", "force-chains", "--at", "0,2,4"}, 0.02);
}

TEST(FigureExport, DisplacementVectorsMatchBaseline)
{
  expect_matches("displacement", {"--kind", "displacement", "--at", "4"}, 0.02);
}

TEST(FigureExport, ParticlesMatchBaseline)
{
  expect_matches("particles", {"--kind", "particles", "--at", "4", "--colour", "displacement",
                               "--view", "iso"}, 0.10);
}

TEST(FigureExport, ClumpsColouredByGrainMatchBaseline)
{
  // The spheres of one clump share a colour, so each clump is seen as one grain.
  expect_matches("clumps", {"--kind", "particles", "--at", "1", "--colour", "grain", "--view", "iso"},
                 0.05, fixture("clump_results.h5"));
}

TEST(FigureExport, CurvesMatchBaseline)
{
  expect_matches("curves", {"--kind", "curves"}, 0.01);
}

TEST(FigureExport, NothingIsCutAtTheImageBorder)
{
  // A label or a panel cut by the edge of the picture leaves ink on its border rows or columns.
  // (A guard: the demo fixture's labels did not reach the border before either; the colour-bar
  // labels drawn over the bar's ends were found by looking.)
  for (const char* kind : {"force-chains", "displacement", "particles"})
    for (const char* size : {"800x500", "1280x720", "1600x1000"})
    {
      TempDir dir;
      const fs::path out = dir / "border.png";
      const Outcome o = run_shearbox(dir.path(),
                                     {"figure", fixture().string(), "--kind", kind, "--size", size,
                                      "--out", out.string()},
                                     headless);
      ASSERT_EQ(o.exit_code, 0) << shown(o);
      const Picture p = load_png(out);
      ASSERT_TRUE(p.image);
      int ink = 0;
      for (int x = 0; x < p.width; ++x)
        ink += p.ink(x, 0) + p.ink(x, p.height - 1);
      for (int y = 0; y < p.height; ++y)
        ink += p.ink(0, y) + p.ink(p.width - 1, y);
      EXPECT_EQ(ink, 0) << kind << " at " << size << " touches its border";
    }
}

TEST(FigureExport, SlabKeepsOnlyItsParticles)
{
  const Picture all = load_png(render("slab_all", {"--kind", "particles", "--at", "0"}));
  const Picture slab = load_png(render("slab_thin", {"--kind", "particles", "--at", "0", "--slab", "14,16"}));
  ASSERT_TRUE(all.image && slab.image);
  // A 2 mm slab of a 30 mm deep box hides most spheres: far less ink, but some.
  EXPECT_LT(slab.ink_fraction(), 0.8 * all.ink_fraction());
  EXPECT_GT(slab.ink_fraction(), 0.02);
}

TEST(FigureExport, DisplacementFromAnEarlierSnapshotIsShorter)
{
  const Picture whole = load_png(render("from_0", {"--kind", "displacement", "--at", "4"}));
  const Picture later = load_png(render("from_2", {"--kind", "displacement", "--at", "4", "--from", "2"}));
  ASSERT_TRUE(whole.image && later.image);
  // The lower box moved 4 mm since the start of shear but only 2 mm since the 2 mm snapshot.
  EXPECT_LT(later.ink_fraction(), 0.8 * whole.ink_fraction());
  EXPECT_GT(later.ink_fraction(), 0.005);
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "force-chains",
                                              "--from", "2", "--out", "f.png"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"--from is for --kind displacement"})) << shown(o);
}

TEST(FigureExport, WorksWithABrokenDisplayVariable)
{
  // OSMesa never talks to X: a DISPLAY naming no server must not matter.
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(),
                             {"figure", fixture().string(), "--kind", "force-chains", "--at", "2",
                              "--size", "400x300", "--out", (dir / "f.png").string()},
                             "env DISPLAY=:93");
  EXPECT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_GT(load_png(dir / "f.png").ink_fraction(), 0.01);
}

TEST(FigureExport, LargeImageWithDpiHasReadableSizeAndResolution)
{
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(),
                             {"figure", fixture().string(), "--kind", "curves", "--size", "4000x3000",
                              "--dpi", "300", "--out", (dir / "big.png").string()},
                             headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const Picture big = load_png(dir / "big.png");
  EXPECT_EQ(big.width, 4000);
  EXPECT_EQ(big.height, 3000);
  const std::string bytes = read_file(dir / "big.png");
  const auto phys = bytes.find("pHYs");
  ASSERT_NE(phys, std::string::npos) << "no resolution chunk";
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + phys + 4);
  const unsigned per_metre = (p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
  EXPECT_EQ(per_metre, 11811u); // 300 dpi
}

TEST(FigureExport, RunsAtOneNormalStressShareOneLabPeakLevel)
{
  // Two runs at 160 kPa (the same file twice): two curves, but the lab peak is listed once.
  TempDir dir;
  const Outcome o = run_shearbox(
    dir.path(), {"figure", fixture().string(), fixture().string(), "--kind", "curves", "--out", "c.svg"},
    headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const std::string svg = read_file(dir / "c.svg");
  std::size_t levels = 0;
  for (auto at = svg.find(">lab peak at 160 kPa</text>"); at != std::string::npos;
       at = svg.find(">lab peak at 160 kPa</text>", at + 1))
    ++levels;
  EXPECT_EQ(levels, 1u);
}

TEST(FigureExport, CurvesAlsoReadAStudyCasesCurvesCsv)
{
  // A study that keeps only curves.csv: the curve drawn from it, labelled by its case directory,
  // its normal stress from the curve where no config.toml lies beside it.
  TempDir dir;
  fs::create_directories(dir / "case_a");
  shearbox::write_curves_csv(dir / "case_a" / "curves.csv", shearbox::read_results(fixture()).curve, false);
  const Outcome o = run_shearbox(dir.path(), {"figure", "case_a/curves.csv", "--kind", "curves", "--out", "c.svg"},
                                 headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  // This short demo run's servo held 163 kPa on average over its shear, which the label says.
  EXPECT_TRUE(std::regex_search(read_file(dir / "c.svg"), std::regex(">case_a \\(16[0-5](\\.[0-9])? kPa\\)</text>")))
    << "label and stress";
  const Outcome particles = run_shearbox(dir.path(), {"figure", "case_a/curves.csv", "--kind", "particles"}, headless);
  EXPECT_NE(particles.exit_code, 0) << "a curves.csv has no snapshots to draw";
}

/// Pixels of the replicate band's shade: the palette's first colour (31, 119, 180) at 60/255 on white.
long band_shade_pixels(const Picture& p)
{
  long count = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      count += std::abs(p.at(x, y, 0) - 202) <= 10 && std::abs(p.at(x, y, 1) - 223) <= 10 &&
               std::abs(p.at(x, y, 2) - 237) <= 10;
  return count;
}

TEST(FigureExport, ReplicatesAreDrawnAsTheirMeanOverABandOfTheirRange)
{
  // Two runs at 160 kPa (the demo's spheres and its clumps) given as replicates: a shaded band
  // between them under one mean line; the same two drawn as runs of their own: no band.
  const std::string second = fixture("clump_results.h5").string();
  const Picture apart = load_png(render("two_runs", {second, "--kind", "curves"}));
  expect_matches("replicates", {second, "--kind", "curves", "--replicates"}, 0.01);
  const Picture band = load_png(output_dir() / "rendered" / "replicates.png");
  ASSERT_TRUE(apart.image && band.image);
  EXPECT_GT(band_shade_pixels(band), 2000);
  EXPECT_LT(band_shade_pixels(apart), band_shade_pixels(band) / 20);

  TempDir dir;
  const Outcome o = run_shearbox(dir.path(),
                                 {"figure", fixture().string(), fixture("clump_results.h5").string(), "--kind",
                                  "curves", "--replicates", "--out", "c.svg"},
                                 headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(read_file(dir / "c.svg"), {">mean and range of 2 runs (160 kPa)</text>"}));
}

TEST(FigureExport, CurvesAsVectorGraphics)
{
  TempDir dir;
  Outcome o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "curves", "--out", "c.svg"},
                           headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const std::string svg = read_file(dir / "c.svg");
  EXPECT_TRUE(mentions(svg, {"<svg", "<polyline", ">shear stress (kPa)</text>",
                             ">horizontal displacement (mm)</text>", ">lab peak at 160 kPa</text>"}));
  o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "curves", "--out", "c.pdf"}, headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_EQ(read_file(dir / "c.pdf").substr(0, 5), "%PDF-");
  // Pictures of particles stay raster.
  o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "particles", "--out", "p.svg"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"only made for --kind curves"})) << shown(o);
  EXPECT_FALSE(fs::exists(dir / "p.svg"));
}

// ---------------------------------------------------------------------------------------------
// Chain width proportional to force, on a synthetic snapshot with two horizontal chains.

RunResult two_chain_result()
{
  RunResult r;
  r.info.shearbox_version = "test";
  r.info.status = "complete";
  r.info.particle_count = 4;
  Snapshot s;
  s.stage = "shear";
  s.position = {Vec3(0.010, 0.01, 0.005), Vec3(0.020, 0.01, 0.005), Vec3(0.010, 0.01, 0.015),
                Vec3(0.020, 0.01, 0.015)};
  s.radius = {0.001, 0.001, 0.001, 0.001};
  s.id = {0, 1, 2, 3};
  s.velocity = s.spin = s.displacement = std::vector<Vec3>(4, Vec3::Zero());
  s.contact_pair = {{0, 1}, {2, 3}};
  s.contact_point = {Vec3(0.015, 0.01, 0.005), Vec3(0.015, 0.01, 0.015)};
  s.contact_normal = {Vec3(-1, 0, 0), Vec3(-1, 0, 0)};
  s.normal_force = {100.0, 200.0};
  s.shear_force = s.rolling_moment = std::vector<Vec3>(2, Vec3::Zero());
  r.snapshots.push_back(s);
  return r;
}

/// Lengths of the runs of ink along image column `x`, ignoring the bottom 30 % (legend, colour
/// bar) and the top 6 % (panel title).
std::vector<int> ink_runs(const Picture& p, int x)
{
  std::vector<int> runs;
  int length = 0;
  for (int y = p.height * 30 / 100; y < p.height * 94 / 100; ++y)
  {
    if (p.ink(x, y))
      ++length;
    else if (length > 0)
    {
      runs.push_back(length);
      length = 0;
    }
  }
  if (length > 0)
    runs.push_back(length);
  return runs;
}

TEST(FigureExport, ChainWidthIsProportionalToForce)
{
  TempDir dir;
  write_results(dir / "two.h5", two_chain_result(), false);
  const Outcome o = run_shearbox(dir.path(),
                             {"figure", (dir / "two.h5").string(), "--kind", "force-chains",
                              "--scale", "200", "--size", "800x800", "--out", (dir / "w.png").string()},
                             headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(o.out, {"full chain width = 200 N"})) << shown(o);
  const Picture p = load_png(dir / "w.png");
  ASSERT_TRUE(p.image);
  fs::copy_file(dir / "w.png", output_dir() / "rendered" / "chain_width.png",
                fs::copy_options::overwrite_existing);
  const auto runs = ink_runs(p, p.width / 2);
  ASSERT_EQ(runs.size(), 2u) << "expected two chains across the middle column of " << dir / "w.png";
  // Bottom chain (first run from the bottom) carries 100 N, the top one 200 N.
  EXPECT_GT(runs[0], 8);
  EXPECT_NEAR(static_cast<double>(runs[1]) / runs[0], 2.0, 0.2)
    << "widths " << runs[0] << " and " << runs[1] << " px";
}

TEST(FigureExport, LiquidBridgesAreDrawnInBlueWhereNoChainRuns)
{
  // The two chains of the test above, and a bridge across a gap between the two upper grains'
  // neighbours: a pair with no normal force and a pull.
  RunResult r = two_chain_result();
  Snapshot& s = r.snapshots[0];
  s.position.push_back(Vec3(0.010, 0.01, 0.010));
  s.position.push_back(Vec3(0.020, 0.01, 0.010));
  s.radius.resize(6, 0.001);
  s.id = {0, 1, 2, 3, 4, 5};
  s.velocity = s.spin = s.displacement = std::vector<Vec3>(6, Vec3::Zero());
  s.contact_pair.push_back({4, 5});
  s.contact_point.push_back(Vec3(0.015, 0.01, 0.010));
  s.contact_normal.push_back(Vec3(-1, 0, 0));
  s.normal_force.push_back(0.0);
  s.shear_force.push_back(Vec3::Zero());
  s.rolling_moment.push_back(Vec3::Zero());
  s.bridge_force = {0.0, 0.0, 0.02};
  TempDir dir;
  write_results(dir / "wet.h5", r, false);
  fs::create_directories(output_dir() / "rendered");
  fs::copy_file(dir / "wet.h5", output_dir() / "rendered" / "liquid_bridge.h5",
                fs::copy_options::overwrite_existing);
  const Outcome o = run_shearbox(dir.path(),
                                 {"figure", (dir / "wet.h5").string(), "--kind", "force-chains",
                                  "--scale", "200", "--size", "800x800", "--out", (dir / "b.png").string()},
                                 headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const Picture p = load_png(dir / "b.png");
  ASSERT_TRUE(p.image);
  fs::copy_file(dir / "b.png", output_dir() / "rendered" / "liquid_bridge.png",
                fs::copy_options::overwrite_existing);
  const auto runs = ink_runs(p, p.width / 2);
  ASSERT_EQ(runs.size(), 3u) << "expected two chains and a bridge across " << dir / "b.png";
  // The bridge (the middle run) is thin and blue; the chains keep their widths.
  EXPECT_LT(runs[1], runs[0]);
  int blue = 0;
  for (int y = p.height * 30 / 100; y < p.height * 94 / 100; ++y)
    if (p.ink(p.width / 2, y) && p.at(p.width / 2, y, 2) > p.at(p.width / 2, y, 0) + 60)
      ++blue;
  EXPECT_GE(blue, runs[1] / 2) << "the bridge is not drawn in blue in " << dir / "b.png";
}

TEST(FigureExport, ChainsAsLinesAreWiderForLargerForces)
{
  TempDir dir;
  write_results(dir / "two.h5", two_chain_result(), false);
  const Outcome o = run_shearbox(dir.path(),
                                 {"figure", (dir / "two.h5").string(), "--kind", "force-chains", "--lines",
                                  "--scale", "200", "--size", "800x800", "--out", (dir / "l.png").string()},
                                 headless);
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  const Picture p = load_png(dir / "l.png");
  ASSERT_TRUE(p.image);
  const auto runs = ink_runs(p, p.width / 2);
  ASSERT_EQ(runs.size(), 2u) << dir / "l.png";
  // 100 N falls in width class 4 of 6 (4 px), 200 N in class 6 (6 px).
  EXPECT_GE(runs[0], 2);
  EXPECT_GT(runs[1], runs[0]);
  EXPECT_LE(runs[1], 8);
}

// ---------------------------------------------------------------------------------------------
// Errors: each a clear message and a non-zero exit, and no picture written.

TEST(FigureErrors, MissingFileIsNamed)
{
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(), {"figure", "nowhere.h5", "--kind", "curves"}, headless);
  EXPECT_NE(o.exit_code, 0);
  EXPECT_TRUE(mentions(o.err + o.out, {"nowhere.h5"})) << shown(o);
}

TEST(FigureErrors, CorruptFileIsNamed)
{
  TempDir dir;
  std::ofstream(dir / "bad.h5") << "this is not HDF5";
  const Outcome o = run_shearbox(dir.path(), {"figure", "bad.h5", "--kind", "force-chains"}, headless);
  EXPECT_EQ(o.exit_code, 3) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"bad.h5"})) << shown(o);
  EXPECT_FALSE(fs::exists(dir / "force-chains.png"));
}

TEST(FigureErrors, FileWithoutSnapshots)
{
  TempDir dir;
  RunResult r = two_chain_result();
  r.snapshots.clear();
  write_results(dir / "none.h5", r, false);
  const Outcome o = run_shearbox(dir.path(), {"figure", "none.h5", "--kind", "force-chains"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"none.h5", "no snapshots"})) << shown(o);
}

TEST(FigureErrors, DisplacementBeyondTheShearedRangeListsWhatExists)
{
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(),
                             {"figure", fixture().string(), "--kind", "force-chains", "--at", "2,9",
                              "--out", (dir / "x.png").string()},
                             headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"no snapshot at 9 mm", "0, 1, 2, 3, 4 mm"})) << shown(o);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(FigureErrors, UnknownKindListsTheKinds)
{
  TempDir dir;
  const Outcome o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "pressure"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"unknown figure kind 'pressure'", "force-chains", "displacement",
                               "particles", "curves"}))
    << shown(o);
}

TEST(FigureErrors, ExistingPictureIsKeptWithoutOverwrite)
{
  TempDir dir;
  std::ofstream(dir / "mine.png") << "precious";
  const Outcome o = run_shearbox(dir.path(),
                             {"figure", fixture().string(), "--kind", "curves", "--out", "mine.png"},
                             headless);
  EXPECT_EQ(o.exit_code, 3) << "a file problem, as for `run` and `export`"
    << shown(o);
  EXPECT_TRUE(mentions(o.err, {"mine.png", "already exists", "--overwrite"})) << shown(o);
  EXPECT_EQ(read_file(dir / "mine.png"), "precious");
}

TEST(FigureErrors, BadSizeAndSlabAreExplained)
{
  TempDir dir;
  Outcome o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "curves", "--size", "big"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"--size big", "WIDTHxHEIGHT"})) << shown(o);
  o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "particles", "--slab", "20,10"}, headless);
  EXPECT_EQ(o.exit_code, 1) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"--slab", "larger"})) << shown(o);
  for (const char* threshold : {"nan", "-5"})
  {
    o = run_shearbox(dir.path(), {"figure", fixture().string(), "--kind", "force-chains", "--threshold", threshold,
                                  "--out", (dir / "t.png").string()}, headless);
    EXPECT_EQ(o.exit_code, 1) << shown(o);
    EXPECT_TRUE(mentions(o.err, {"--threshold", "0 N or more"})) << shown(o);
  }
  EXPECT_FALSE(fs::exists(dir / "t.png"));
}
} // namespace
