// Studies: a study file expanded into its cases (grid, named cases, seeds, gathered files) and
// refused with the line and the reason when it is wrong; and `shearbox study` as a user runs it:
// --list, --case K, a failing case that does not stop the others, a study killed with SIGKILL
// that continues without recomputing what was complete and gives the same curves as one that
// never stopped, and the same study over two MPI ranks.
#include "cli_process.hpp"
#include "study/case_cost.hpp"
#include "study/case_record.hpp"
#include "study/study_cases.hpp"
#include "study/study_index.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <random>
#include <regex>
#include <set>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox;
using namespace shearbox::test_support;

const fs::path quick_box = fs::path(SHEARBOX_SOURCE_DIR) / "tests/data/quick_box.toml";

fs::path write(const TempDir& dir, const std::string& name, const std::string& text)
{
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string study_text(const std::string& name, const std::string& rest)
{
  return "[study]\nname = \"" + name + "\"\nbase = \"" + quick_box.string() + "\"\n" + rest;
}

/// Half a millimetre of shear, no snapshots: a case takes a second or two.
const std::string short_cases = "[set]\ntest.shear_displacement = 0.0005\ntest.snapshot_displacements = []\n"
                                "output.checkpoint_interval = 0.2\n";

/// A case's status record (written after all its other files) that says it is complete.
bool is_complete_record(const fs::path& file)
{
  if (file.filename() != "status.toml")
    return false;
  const std::optional<CaseRecord> r = read_case_record(file);
  return r && r->status == "complete";
}

std::string error_of(const fs::path& file)
{
  try
  {
    (void)expand_cases(load_study(file));
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return "(no error)";
}
} // namespace

TEST(StudyFile, GridNamedCasesAndSeedsExpandToEveryCombination)
{
  const TempDir dir;
  const fs::path file = write(dir, "s.toml", study_text("sweep", "seeds = [1, 2]\n" + short_cases +
                                                                     "[grid]\n\"material.rolling_friction\" = [0.1, 0.3, 0.5]\n"
                                                                     "test.normal_stress = [40e3, 80e3]\n"
                                                                     "[[case]]\nname = \"dense\"\nspecimen.generation_friction = 0.05\n"
                                                                     "[[case]]\nname = \"loose\"\nspecimen.generation_friction = 0.5\n"));
  const std::vector<StudyCase> cases = expand_cases(load_study(file));
  ASSERT_EQ(cases.size(), 2u * 3u * 2u * 2u);
  std::set<std::string> names;
  for (std::size_t k = 0; k < cases.size(); ++k)
  {
    EXPECT_EQ(cases[k].index, k);
    names.insert(cases[k].name);
  }
  EXPECT_EQ(names.size(), cases.size()) << "every case has its own directory";
  // The seed varies fastest, then the last grid key; named cases slowest.
  EXPECT_EQ(cases[0].name, "sweep/dense_rolling_friction=0.1_normal_stress=40000_seed=1");
  EXPECT_EQ(cases[1].name, "sweep/dense_rolling_friction=0.1_normal_stress=40000_seed=2");
  EXPECT_EQ(cases[2].name, "sweep/dense_rolling_friction=0.1_normal_stress=80000_seed=1");
  EXPECT_EQ(cases[12].name, "sweep/loose_rolling_friction=0.1_normal_stress=40000_seed=1");
  const Parameters p = case_parameters(cases[23]);
  EXPECT_EQ(p.real("material.rolling_friction"), 0.5);
  EXPECT_EQ(p.real("test.normal_stress"), 80e3);
  EXPECT_EQ(p.integer("specimen.seed"), 2);
  EXPECT_EQ(p.real("specimen.generation_friction"), 0.5);
  EXPECT_EQ(p.real("test.shear_displacement"), 0.0005);
  EXPECT_EQ(p.real("material.friction"), 0.3) << "what no override names stays the base's";
  ASSERT_EQ(cases[23].varied.size(), 3u);
  EXPECT_EQ(cases[23].varied[2].first, "specimen.seed");
}

TEST(StudyFile, TheGridsFirstKeyInTheFileVariesSlowestWhateverItsName)
{
  // toml++ keeps a table's keys sorted; the study reads them in the order they are written.
  const TempDir dir;
  const fs::path file = write(dir, "s.toml", study_text("s", "[grid]\ntest.normal_stress = [40e3, 80e3]\n"
                                                            "material.friction = [0.2, 0.4]\n"));
  const std::vector<StudyCase> cases = expand_cases(load_study(file));
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].name, "s/normal_stress=40000_friction=0.2");
  EXPECT_EQ(cases[1].name, "s/normal_stress=40000_friction=0.4");
  EXPECT_EQ(cases[2].name, "s/normal_stress=80000_friction=0.2");
}

TEST(StudyFile, AGatheringRunsItsStudiesOneAfterTheOther)
{
  const TempDir dir;
  write(dir, "a.toml", study_text("a", "replicates = 3\n"));
  write(dir, "b.toml", study_text("b", "[grid]\nmaterial.friction = [0.2, 0.4]\n"));
  const fs::path all = write(dir, "all.toml", "[study]\nname = \"all\"\ninclude = [\"a.toml\", \"b.toml\"]\n");
  const std::vector<StudyCase> cases = expand_cases(load_study(all));
  ASSERT_EQ(cases.size(), 5u);
  EXPECT_EQ(cases[0].name, "a/seed=1");
  EXPECT_EQ(cases[2].name, "a/seed=3");
  EXPECT_EQ(cases[3].name, "b/friction=0.2");
  EXPECT_EQ(cases[4].index, 4u);
  const fs::path single = write(dir, "one.toml", study_text("one", ""));
  ASSERT_EQ(expand_cases(load_study(single)).size(), 1u);
  EXPECT_EQ(expand_cases(load_study(single))[0].name, "one/base");
}

TEST(StudyFile, EveryShippedStudyAndLessonExpandsToValidCasesThatWarnOfNothing)
{
  int files = 0;
  for (const char* folder : {"resources/studies", "resources/lessons"})
    for (const auto& entry : fs::directory_iterator(fs::path(SHEARBOX_SOURCE_DIR) / folder))
    {
      if (entry.path().extension() != ".toml")
        continue;
      ++files;
      SCOPED_TRACE(entry.path().string());
      std::vector<StudyCase> cases;
      ASSERT_NO_THROW(cases = expand_cases(load_study(entry.path())));
      EXPECT_FALSE(cases.empty());
      for (const StudyCase& c : cases)
      {
        Parameters p;
        ASSERT_NO_THROW(p = case_parameters(c)) << c.name;
        EXPECT_EQ(p.unit_warnings(), std::vector<std::string>{}) << c.name;
      }
    }
  EXPECT_GE(files, 20) << "the reference study's files and the lessons";
}

TEST(StudyFile, MistakesAreNamedWithTheirLine)
{
  const TempDir dir;
  EXPECT_TRUE(mentions(error_of(write(dir, "u.toml", study_text("u", "[set]\nmaterial.fricton = 0.3\n"))),
                       {"u.toml:5", "material.fricton"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "g.toml", study_text("g", "[grid]\nmaterial.friction = 0.3\n"))),
                       {"g.toml:5", "grid material.friction must be a non-empty list"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "k.toml", study_text("k", "sedes = [1]\n"))), {"k.toml:4", "unknown key study.sedes"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "t.toml", study_text("t", "[grd]\n"))), {"unknown table [grd]"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "b.toml", "[study]\nbase = \"nowhere.toml\"\n")), {"study.base 'nowhere.toml' does not exist"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "d.toml", study_text("d", "seeds = [1, 1]\n"))), {"lists a seed twice"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "c.toml", study_text("c", "[[case]]\nname = \"x\"\n[[case]]\nname = \"x\"\n"))),
                       {"two cases are named 'x'"}));
  write(dir, "loop.toml", "[study]\ninclude = [\"loop2.toml\"]\n");
  write(dir, "loop2.toml", "[study]\ninclude = [\"loop.toml\"]\n");
  EXPECT_TRUE(mentions(error_of(dir / "loop.toml"), {"includes itself"}));
  write(dir, "x.toml", study_text("same", ""));
  write(dir, "y.toml", study_text("same", ""));
  EXPECT_TRUE(mentions(error_of(write(dir, "xy.toml", "[study]\ninclude = [\"x.toml\", \"y.toml\"]\n")),
                       {"two included studies are named 'same'"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "s.toml", "[study\nname = 1")), {"s.toml:1", "TOML syntax error"}));
  // Two cases that would share a directory: a value listed twice, values alike to six digits.
  EXPECT_TRUE(mentions(error_of(write(dir, "twice.toml", study_text("twice", "[grid]\nmaterial.friction = [0.3, 0.5, 0.5]\n"))),
                       {"cases 1 and 2 (study 'twice') are both named 'twice/friction=0.5'"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "alike.toml", study_text("alike", "[grid]\nmaterial.friction = [0.1, 0.10000001]\n"))),
                       {"both named 'alike/friction=0.1'"}));
  write(dir, "inner.toml", study_text("inner", ""));
  write(dir, "outer1.toml", "[study]\nname = \"o1\"\ninclude = [\"inner.toml\"]\n");
  write(dir, "outer2.toml", "[study]\nname = \"o2\"\ninclude = [\"inner.toml\"]\n");
  EXPECT_TRUE(mentions(error_of(write(dir, "both.toml", "[study]\ninclude = [\"outer1.toml\", \"outer2.toml\"]\n")),
                       {"both named 'inner/base'"})) << "one study reached through two gatherings";
  // What the report would stumble on after the study ran is refused before it runs.
  EXPECT_TRUE(mentions(error_of(write(dir, "by.toml", study_text("by", "series_by = \"rolling_friction\"\n"))),
                       {"by.toml:4", "study.series_by = \"rolling_friction\" is neither \"case\" nor a parameter"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "keep.toml", "[study]\nkeep = [\"curves\"]\ninclude = [\"inner.toml\"]\n")),
                       {"keep.toml:2", "a study that includes others has no keep of its own"}));
  EXPECT_TRUE(mentions(error_of(dir / "missing.toml"), {"cannot open study file", "no such file"}));
  // A value given two ways, where one would silently win.
  EXPECT_TRUE(mentions(error_of(write(dir, "q.toml", study_text("q", "[grid]\n\"material.friction\" = [0.5]\n"
                                                                  "material.friction = [0.6, 0.7]\n"))),
                       {"q.toml:", "the grid gives material.friction twice"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "qs.toml", study_text("qs", "[set]\n\"material.friction\" = 0.5\n"
                                                                   "material.friction = 0.6\n"))),
                       {"material.friction is given twice"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "sg.toml", study_text("sg", "[set]\nmaterial.friction = 0.5\n"
                                                                   "[grid]\nmaterial.friction = [0.6, 0.7]\n"))),
                       {"the grid varies material.friction and [set] fixes it too"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "cg.toml", study_text("cg", "[grid]\nmaterial.friction = [0.6, 0.7]\n"
                                                                   "[[case]]\nname = \"a\"\nmaterial.friction = 0.5\n"))),
                       {"cg.toml:6", "case 'a' sets material.friction, which the grid varies"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "ss.toml", study_text("ss", "seeds = [1, 2]\n[set]\nspecimen.seed = 7\n"))),
                       {"[set] fixes specimen.seed and study.seeds"}));
  EXPECT_TRUE(mentions(error_of(write(dir, "cs.toml", study_text("cs", "seeds = [1, 2]\n[[case]]\nname = \"a\"\n"
                                                                   "specimen.seed = 7\n"))),
                       {"case 'a' sets specimen.seed"}));
  // A name no file system takes as a directory.
  EXPECT_TRUE(mentions(error_of(write(dir, "long.toml", study_text("long", "[[case]]\nname = \"" + std::string(300, 'a') +
                                                                       "\"\n"))),
                       {"case 0 (study 'long') would be a directory named", "300 characters"}));
}

TEST(CaseCost, FollowsTheRunTimesOfScaleAndSpeed)
{
  Parameters x3;
  x3.set("specimen.scale", 3.0);
  const double base = relative_cost(x3);
  ASSERT_GT(base, 0.0);
  Parameters x2 = x3, fast = x3, clumps = x3;
  x2.set("specimen.scale", 2.0);
  fast.set("test.shear_velocity", 0.02);
  clumps.set("specimen.grain_shape", std::string("clump"));
  // Measured in paper_quick (2026-12-24, one thread a case): x2 at 0.02 m/s 102.8 s, x3 20.4 s;
  // x3 at 0.01 m/s 38-42 s against 0.02 m/s 18-22 s.
  EXPECT_NEAR(relative_cost(x2) / base, 102.8 / 20.4, 0.3);
  EXPECT_DOUBLE_EQ(relative_cost(fast) / base, 0.5);
  EXPECT_DOUBLE_EQ(relative_cost(clumps) / base, 2.0) << "two spheres a grain";
  // The automatic step is the engine's: 0.75 x its critical step of x3 grains (shearbox info:
  // 3.533e-7 s at real size, three times that at x3).
  Parameters fixed = x3;
  fixed.set("solver.time_step", 0.75 * 3.0 * 3.533e-7);
  EXPECT_NEAR(relative_cost(fixed) / base, 1.0, 1e-3);
  fixed.set("solver.time_step", 0.5 * 3.0 * 3.533e-7);
  EXPECT_NEAR(relative_cost(fixed) / base, 1.5, 2e-3) << "a smaller step costs more";
}

TEST(CaseCost, TheCostliestStartFirstAndTiesKeepTheirOrder)
{
  const std::vector<double> cost = {1.0, 5.0, 1.0, 2.0, 5.0};
  const std::vector<std::size_t> order =
    costliest_first({0, 1, 2, 3, 4}, [&](std::size_t k) { return cost[k]; });
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 4, 3, 0, 2}));
}

TEST(StudyCli, ListAndOneCaseOfABatchArray)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases + "[grid]\nmaterial.friction = [0.2, 0.3, 0.4]\n"));
  const Outcome list = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--list"});
  ASSERT_EQ(list.exit_code, 0) << shown(list);
  EXPECT_TRUE(mentions(list.out, {"0  s/friction=0.2", "1  s/friction=0.3", "2  s/friction=0.4", "pending"}));

  const Outcome one = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--case", "1", "-q"});
  ASSERT_EQ(one.exit_code, 0) << shown(one);
  EXPECT_TRUE(fs::exists(dir / "out/cases/s/friction=0.3/curves.csv"));
  EXPECT_FALSE(fs::exists(dir / "out/cases/s/friction=0.2"));
  const std::string csv = read_file(dir / "out/study.csv");
  EXPECT_TRUE(mentions(csv, {"0,s/friction=0.2,s,,0.2,pending", "1,s/friction=0.3,s,,0.3,complete"}));
  const Outcome after = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--list"});
  EXPECT_TRUE(mentions(after.out, {"s/friction=0.3", "complete"}));

  const Outcome beyond = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--case", "3"});
  EXPECT_EQ(beyond.exit_code, 1);
  EXPECT_TRUE(mentions(beyond.err, {"--case 3", "cases 0 to 2"}));
}

TEST(StudyCli, AnEditedStudyDoesNotTakeTheFinishedCasesOfItsOldConfiguration)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\n"));
  const Outcome first = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  ASSERT_EQ(first.exit_code, 0) << shown(first);
  const std::string curve = read_file(dir / "out/cases/s/a/curves.csv");
  // Same case name, another value: the finished case is not this one.
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\nmaterial.rolling_friction = 0.5\n"));
  const Outcome edited = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  EXPECT_EQ(edited.exit_code, 2) << shown(edited);
  EXPECT_TRUE(mentions(edited.err, {"s/a: FAILED", "another configuration", "material.rolling_friction"})) << shown(edited);
  EXPECT_EQ(read_file(dir / "out/cases/s/a/curves.csv"), curve) << "the old case is left as it was";
  // The index is of the study as it is now: that case failed, not complete with the old numbers.
  const std::string index = read_file(dir / "out/study.csv");
  EXPECT_TRUE(mentions(index, {",failed,", "another configuration"})) << index;
  EXPECT_FALSE(mentions(index, {",complete,"})) << index;
  const Outcome list = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--list"});
  EXPECT_TRUE(mentions(list.out, {"s/a", "complete for another configuration"})) << shown(list);
}

TEST(StudyCli, OneStudyAtATimeIntoAFolder)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases));
  fs::create_directories(dir / "out");
  const int held = ::open((dir / "out/study.lock").c_str(), O_RDWR | O_CREAT, 0644); // as a running study holds it
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const Outcome second = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  EXPECT_EQ(second.exit_code, 3) << shown(second);
  EXPECT_TRUE(mentions(second.err, {"another shearbox study is writing into out"})) << shown(second);
  EXPECT_FALSE(fs::exists(dir / "out/cases")) << "nothing was run";
  ::close(held);
  // The tasks of a batch array share the folder: a --case run beside another goes on.
  const int task = ::open((dir / "out/study.lock").c_str(), O_RDWR);
  ASSERT_EQ(::flock(task, LOCK_SH | LOCK_NB), 0);
  const Outcome beside = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--case", "0", "-q"});
  EXPECT_EQ(beside.exit_code, 0) << shown(beside);
  ::close(task);
  const Outcome after = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  EXPECT_EQ(after.exit_code, 0) << shown(after);

  // A finished case whose status.toml lost a number is neither taken nor run again over its files
  // without being asked.
  const fs::path status = dir / "out/cases/s/base/status.toml";
  const std::string whole = read_file(status);
  std::ofstream(status) << std::regex_replace(whole, std::regex("residual_stress_ratio = [^\n]*\n"), "");
  const std::string curve = read_file(dir / "out/cases/s/base/curves.csv");
  const Outcome damaged = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  EXPECT_EQ(damaged.exit_code, 2) << shown(damaged);
  EXPECT_TRUE(mentions(read_file(dir / "out/study.csv"), {",failed,", "lacks summary.residual_stress_ratio",
                                                          "--retry-failed"}));
  EXPECT_EQ(read_file(dir / "out/cases/s/base/curves.csv"), curve);
  const Outcome retried = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--retry-failed", "-q"});
  EXPECT_EQ(retried.exit_code, 0) << shown(retried);
  EXPECT_TRUE(mentions(read_file(status), {"residual_stress_ratio"}));
  const Outcome none = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--jobs", "0"});
  EXPECT_NE(none.exit_code, 0) << "no jobs is not the default: " << shown(none);
}

TEST(StudyCli, AFinishedCaseMovedByACaseAddedBeforeItIsPlacedAnew)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\n[[case]]\nname = \"c\"\n"
                                                     "material.friction = 0.4\n"));
  const Outcome first = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  ASSERT_EQ(first.exit_code, 0) << shown(first);
  ASSERT_TRUE(mentions(read_file(dir / "out/cases/s/c/case.toml"), {"index = 1"}));
  const std::string curve = read_file(dir / "out/cases/s/c/curves.csv");
  // "b" goes between them: c is now case 2, and the report reads its place from case.toml.
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\n[[case]]\nname = \"b\"\n"
                                                     "material.friction = 0.2\n[[case]]\nname = \"c\"\n"
                                                     "material.friction = 0.4\n"));
  const Outcome again = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  ASSERT_EQ(again.exit_code, 0) << shown(again);
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/c/case.toml"), {"index = 2", "name = 's/c'"}));
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/b/case.toml"), {"index = 1"}));
  EXPECT_EQ(read_file(dir / "out/cases/s/c/curves.csv"), curve) << "c was not run again";
}

TEST(StudyIndexFile, ExpectsWhatRunsAndChecksACaseAgainWhenItFinishesAgain)
{
  const TempDir dir;
  std::string base = read_file(quick_box);
  write(dir, "base.toml", base);
  write(dir, "s.toml", "[study]\nname = \"s\"\nbase = \"" + (dir / "base.toml").string() + "\"\n" + short_cases +
                         "[[case]]\nname = \"a\"\n");
  const Outcome first = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  ASSERT_EQ(first.exit_code, 0) << shown(first);
  StudyIndex index(dir / "out", "s.toml", expand_cases(load_study(dir / "s.toml")));

  // The base file edited while the study runs: the index still expects what the study runs.
  const auto at = base.find("friction = 0.3");
  ASSERT_NE(at, std::string::npos);
  write(dir, "base.toml", base.replace(at, 14, "friction = 0.5"));
  index.write();
  EXPECT_TRUE(mentions(read_file(dir / "out/study.csv"), {",complete,"}));
  // A fresh index is of the study as it is now: the finished case is of another configuration.
  StudyIndex(dir / "out", "s.toml", expand_cases(load_study(dir / "s.toml"))).write();
  EXPECT_TRUE(mentions(read_file(dir / "out/study.csv"), {",failed,", "another configuration"}));

  // The case finished again (its record rewritten) under a configuration that is not the study's:
  // checked again, not taken from the check made before.
  const fs::path record_file = dir / "out/cases/s/a/status.toml";
  std::optional<CaseRecord> record = read_case_record(record_file);
  ASSERT_TRUE(record.has_value());
  std::string config = read_file(dir / "out/cases/s/a/config.toml");
  const auto in_case = config.find("rolling_friction = 0.25");
  ASSERT_NE(in_case, std::string::npos) << config;
  write(dir, "out/cases/s/a/config.toml", config.replace(in_case, 23, "rolling_friction = 0.40"));
  record->finished = "2100-01-01T00:00:00Z";
  write_case_record(record_file, *record);
  index.write();
  EXPECT_TRUE(mentions(read_file(dir / "out/study.csv"), {",failed,", "another configuration"}));
}

TEST(StudyCli, ATestTheStudyHoldsTwiceRunsOnce)
{
  const TempDir dir;
  // "b" is "a" under another name (the value a grid would give it too), "c" another test.
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\nmaterial.friction = 0.3\n[[case]]\n"
                                                     "name = \"b\"\nmaterial.friction = 0.3\n[[case]]\nname = \"c\"\n"
                                                     "material.friction = 0.4\n"));
  const Outcome o = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--jobs", "2"});
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"s/a: complete", "s/b: complete", "s/c: complete"})) << shown(o);
  EXPECT_EQ(read_file(dir / "out/cases/s/b/curves.csv"), read_file(dir / "out/cases/s/a/curves.csv"));
  EXPECT_NE(read_file(dir / "out/cases/s/c/curves.csv"), read_file(dir / "out/cases/s/a/curves.csv"));
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/b/log.txt"), {"the same configuration as", "cases/s/a"}));
  EXPECT_FALSE(mentions(read_file(dir / "out/cases/s/b/log.txt"), {"particles"})) << "b never ran";
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/b/case.toml"), {"name = 's/b'"})) << "b's own description";
  EXPECT_TRUE(mentions(read_file(dir / "out/study.csv"), {"s/a,s,a,complete", "s/b,s,b,complete"}));

  // A third name for the same test, added later, takes the finished one's results at once.
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\nmaterial.friction = 0.3\n[[case]]\n"
                                                     "name = \"b\"\nmaterial.friction = 0.3\n[[case]]\nname = \"c\"\n"
                                                     "material.friction = 0.4\n[[case]]\nname = \"d\"\n"
                                                     "material.friction = 0.3\n"));
  const Outcome again = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  ASSERT_EQ(again.exit_code, 0) << shown(again);
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/d/log.txt"), {"the same configuration as"}));
  EXPECT_FALSE(mentions(read_file(dir / "out/cases/s/d/log.txt"), {"particles"})) << "nothing simulated";
  EXPECT_EQ(read_file(dir / "out/cases/s/d/curves.csv"), read_file(dir / "out/cases/s/a/curves.csv"));
}

TEST(StudyCli, AFailingCaseIsReportedAndTheOthersRun)
{
  const TempDir dir;
  // The middle case asks for a time step far above the stable one: refused when it starts.
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\n[[case]]\nname = \"unstable\"\n"
                                                     "solver.time_step = 2e-4\n[[case]]\nname = \"c\"\n"));
  const Outcome o = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--jobs", "2"});
  EXPECT_EQ(o.exit_code, 2) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"case 1 s/unstable: FAILED", "critical time step", "case 0 s/a: complete",
                               "case 2 s/c: complete", "some cases failed"}));
  const std::string csv = read_file(dir / "out/study.csv");
  EXPECT_TRUE(mentions(csv, {"s/unstable,s,unstable,failed", "critical time step"}));
  // Run again: the failure is reported, not recomputed, unless asked.
  const Outcome again = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_TRUE(mentions(again.err, {"2/3 complete, 1 failed; 0 running"}));
}

TEST(StudyCli, ASuspiciousValueInACaseIsWarnedAboutBeforeAnyCaseRuns)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases + "[[case]]\nname = \"a\"\n[[case]]\nname = \"slow_cap\"\n"
                                                     "test.servo_max_velocity = 0.02\n[[case]]\nname = \"also\"\n"
                                                     "test.servo_max_velocity = 0.02\n"));
  const Outcome o = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--case", "1,2"});
  EXPECT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"warning: test.servo_max_velocity = 0.02 m/s lets the cap follow a dilation no steeper "
                               "than 0.40 mm per mm", "(cases 1, 2)", "case 1 s/slow_cap: complete"}))
    << o.err;
  EXPECT_LT(o.err.find("warning: test.servo"), o.err.find("case 1 s/slow_cap: complete")) << "warned before it ran";
  const Outcome own = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "--case", "0"});
  EXPECT_EQ(own.exit_code, 0) << shown(own);
  EXPECT_EQ(own.err.find("warning"), std::string::npos) << "a batch task warns of its own cases: " << own.err;
  write(dir, "t.toml", study_text("t", short_cases + "[[case]]\nname = \"a\"\ntest.servo_max_velocity = 0.02\n"));
  const Outcome one = run_shearbox(dir.path(), {"study", "t.toml", "--out", "out_t", "--list"});
  EXPECT_EQ(one.err.find("warning"), std::string::npos) << "--list runs nothing and warns of nothing";
}

TEST(StudyCli, ACaseThatWarnedSaysSoInTheIndexTheSummaryTheResultsAndTheReport)
{
  const TempDir dir;
  // Equilibration given 100 steps: it stops short of equilibrium, says so, and the case goes on.
  write(dir, "s.toml", study_text("s", short_cases + "specimen.max_equilibrium_steps = 100\n[[case]]\nname = \"hurried\"\n"));
  const Outcome o = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out"});
  ASSERT_EQ(o.exit_code, 0) << shown(o);
  EXPECT_TRUE(mentions(o.err, {"case 0 s/hurried: complete (warned: see its log.txt)"})) << shown(o);
  const std::string csv = read_file(dir / "out/study.csv");
  EXPECT_TRUE(mentions(csv, {"wall_seconds,warnings,error\n", "s/hurried,s,hurried,complete", "equilibration stopped after"})) << csv;
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/hurried/log.txt"), {"warning: equilibration stopped after"}));
  EXPECT_TRUE(mentions(read_file(dir / "out/cases/s/hurried/summary.json"), {"\"warnings\"", "equilibration stopped after"}));
  const Outcome info = run_shearbox(dir.path(), {"info", "out/cases/s/hurried/results.h5"});
  ASSERT_EQ(info.exit_code, 0) << shown(info);
  EXPECT_TRUE(mentions(info.out, {"WARNING           equilibration stopped after"})) << info.out;
  const Outcome report = run_shearbox(dir.path(), {"report", "out"});
  ASSERT_EQ(report.exit_code, 0) << shown(report);
  EXPECT_TRUE(mentions(read_file(dir / "out/report/index.html"),
                       {"complete, warned", "<h3>Warnings</h3>", "s/hurried: equilibration stopped after"}));
}

TEST(StudyCli, AStudyKilledAtARandomMomentContinuesWithoutRecomputingAndGivesTheSameCurves)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", "seeds = [1, 2]\n" + short_cases + "[grid]\nmaterial.friction = [0.2, 0.4]\n"));
  const Outcome whole = run_shearbox(dir.path(), {"study", "s.toml", "--out", "whole", "--jobs", "2", "-q"});
  ASSERT_EQ(whole.exit_code, 0) << shown(whole);

  // Kill while some cases are complete and others have a checkpoint: at a random moment up to a
  // tenth of a second after a case's status record says complete while another case's checkpoint
  // exists. (A delay drawn as a share of the whole run's time missed that state on a loaded CI
  // machine, where the killed run went slower than the timed one.)
  write(dir, "kill_when_mixed.sh",
        "\"$@\" &\npid=$!\n"
        "while kill -0 $pid 2>/dev/null; do\n"
        "  if grep -qs \"^status = 'complete'\" killed/cases/s/*/status.toml &&\n"
        "     [ -n \"$(find killed -name checkpoint.h5 2>/dev/null)\" ]; then\n"
        "    sleep \"$KILL_DELAY\"; kill -9 $pid; break\n"
        "  fi\n"
        "  sleep 0.01\n"
        "done\n"
        "wait $pid\n");
  std::mt19937 random(std::random_device{}());
  bool mixed = false;
  for (int attempt = 0; attempt < 8 && !mixed; ++attempt)
  {
    fs::remove_all(dir / "killed");
    const double delay = std::uniform_real_distribution<double>(0.0, 0.1)(random);
    const Outcome k = run_shearbox(dir.path(), {"study", "s.toml", "--out", "killed", "--jobs", "2", "-q"},
                                   "KILL_DELAY=" + std::to_string(delay) + " sh kill_when_mixed.sh ");
    int complete = 0, checkpoints = 0;
    for (const auto& c : fs::recursive_directory_iterator(dir / "killed"))
    {
      complete += is_complete_record(c.path());
      checkpoints += c.path().filename() == "checkpoint.h5";
    }
    mixed = k.exit_code == 137 && complete >= 1 && checkpoints >= 1;
  }
  ASSERT_TRUE(mixed) << "no kill left both a complete case and a checkpoint";
  // A case is finished once its status record says so: that record is written last, so a kill
  // between its curves.csv and its record leaves a case that is rightly run again.
  std::map<fs::path, fs::file_time_type> finished;
  for (const auto& c : fs::recursive_directory_iterator(dir / "killed"))
    if (is_complete_record(c.path()))
      for (const char* file : {"curves.csv", "summary.json", "results.h5"})
        if (const fs::path p = c.path().parent_path() / file; fs::exists(p))
          finished[p] = fs::last_write_time(p);

  const Outcome resumed = run_shearbox(dir.path(), {"study", "s.toml", "--out", "killed", "--jobs", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << shown(resumed);
  for (const auto& [path, time] : finished)
    EXPECT_EQ(fs::last_write_time(path), time) << path << " was computed again";
  bool continued = false;
  for (const auto& c : fs::recursive_directory_iterator(dir / "killed"))
    if (c.path().filename() == "log.txt")
      continued = continued || read_file(c.path()).find("continuing from its checkpoint") != std::string::npos;
  EXPECT_TRUE(continued);
  for (const char* name : {"friction=0.2_seed=1", "friction=0.2_seed=2", "friction=0.4_seed=1", "friction=0.4_seed=2"})
  {
    const fs::path curve = fs::path("cases/s") / name / "curves.csv";
    EXPECT_EQ(read_file(dir / "whole" / curve), read_file(dir / "killed" / curve)) << name;
    EXPECT_FALSE(fs::exists(dir / "killed/cases/s" / name / "checkpoint.h5"));
  }
}

TEST(StudyCli, TwoMpiRanksShareTheCasesAndGiveTheSameCurves)
{
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun is not installed (openmpi-bin)";
  const TempDir dir;
  write(dir, "s.toml", study_text("s", short_cases + "[grid]\nmaterial.friction = [0.2, 0.3, 0.4]\n"));
  const Outcome threads = run_shearbox(dir.path(), {"study", "s.toml", "--out", "threads", "-q"});
  ASSERT_EQ(threads.exit_code, 0) << shown(threads);
  // run_shearbox puts the environment before the binary: here, the MPI launcher.
  const Outcome mpi = run_shearbox(dir.path(), {"study", "s.toml", "--out", "mpi"},
                                   "mpirun --allow-run-as-root --oversubscribe -np 2 ");
  ASSERT_EQ(mpi.exit_code, 0) << shown(mpi);
  EXPECT_TRUE(mentions(mpi.err, {"over 2 ranks", "[rank 0] case 0", "[rank 1] case 1", "[rank 0] case 2"}));
  for (const char* name : {"friction=0.2", "friction=0.3", "friction=0.4"})
  {
    const fs::path curve = fs::path("cases/s") / name / "curves.csv";
    EXPECT_EQ(read_file(dir / "threads" / curve), read_file(dir / "mpi" / curve)) << name;
  }
  EXPECT_EQ(read_file(dir / "mpi/study.csv").substr(0, 200), read_file(dir / "threads/study.csv").substr(0, 200));

  // More ranks than cases: the rank without a case runs none (it must not take them all).
  write(dir, "one.toml", study_text("one", short_cases));
  const Outcome one = run_shearbox(dir.path(), {"study", "one.toml", "--out", "one"}, "mpirun --allow-run-as-root --oversubscribe -np 2 ");
  ASSERT_EQ(one.exit_code, 0) << shown(one);
  EXPECT_NE(one.err.find("[rank 0] case 0 one/base: complete"), std::string::npos) << one.err;
  EXPECT_EQ(one.err.find("[rank 1] case 0"), std::string::npos) << one.err;
}

TEST(StudyCli, AReportGivesEveryClaimAVerdictAndDrawsTheCurves)
{
  const TempDir dir;
  write(dir, "s.toml", study_text("s", "seeds = [1, 2]\nfigure = \"5\"\npanel_by = \"test.normal_stress\"\n" + short_cases +
                                         "[grid]\ntest.normal_stress = [80e3, 160e3]\n"));
  const Outcome study = run_shearbox(dir.path(), {"study", "s.toml", "--out", "out", "-q"});
  ASSERT_EQ(study.exit_code, 0) << shown(study);
  const Outcome report = run_shearbox(dir.path(), {"report", "out"}, "env -u DISPLAY ");
  if (report.exit_code == 1 && mentions(report.err, {"subcommand"})) // CLI11: no such subcommand
    GTEST_SKIP() << "built without the figure export: " << report.err;
  ASSERT_EQ(report.exit_code, 0) << shown(report);
  const std::string claims = read_file(dir / "out/claims.json");
  for (int k = 1; k <= 10; ++k)
    EXPECT_NE(claims.find("\"claim\" : " + std::to_string(k) + ",") , std::string::npos) << "claim " << k << " in\n" << claims;
  EXPECT_TRUE(mentions(claims, {"\"verdict\" : \"does not hold\"", "\"verdict\" : \"not run\"", "\"criterion\""}));
  // Half a millimetre of shear at x3: the peak is far above the lab's at 160 kPa (claim 1), and
  // the sweeps were not run (claims 4-8).
  const std::string page = read_file(dir / "out/report/index.html");
  EXPECT_TRUE(mentions(page, {"Claims of the reference study", "Strength envelopes", "s/normal_stress=80000_seed=1"}));
  EXPECT_TRUE(fs::exists(dir / "out/report/s_80_kPa.png"));
  EXPECT_TRUE(fs::exists(dir / "out/report/s_160_kPa.png"));

  const Outcome nothing = run_shearbox(dir.path(), {"report", "."}, "env -u DISPLAY ");
  EXPECT_EQ(nothing.exit_code, 3);
  EXPECT_TRUE(mentions(nothing.err, {"holds no study"}));

  // A case an earlier study file left in the folder (a replicate that would change the scatter
  // the claims are judged by) is named and not pooled: the verdicts are those of the study.
  fs::create_directories(dir / "out/cases/s/old");
  for (const char* f : {"status.toml", "config.toml", "curves.csv"})
    fs::copy_file(dir / "out/cases/s/normal_stress=160000_seed=1" / f, dir / "out/cases/s/old" / f);
  std::ofstream(dir / "out/cases/s/old/case.toml") << "index = 7\nname = 's/old'\nstudy = 's'\nfigure = '5'\n"
                                                       "[varied]\n'test.normal_stress' = 160000.0\n";
  const Outcome with_old = run_shearbox(dir.path(), {"report", "out"}, "env -u DISPLAY ");
  ASSERT_EQ(with_old.exit_code, 0) << shown(with_old);
  EXPECT_TRUE(mentions(with_old.err, {"s/old: it is not a case of the study as last run"})) << shown(with_old);
  EXPECT_EQ(read_file(dir / "out/claims.json"), claims) << "the left-over case changed the verdicts";
  fs::rename(dir / "out/study.csv", dir / "study.csv.kept");
  (void)run_shearbox(dir.path(), {"report", "out"}, "env -u DISPLAY ");
  EXPECT_NE(read_file(dir / "out/claims.json"), claims) << "without an index it is pooled: the check above could fail";
  fs::rename(dir / "study.csv.kept", dir / "out/study.csv");

  // A case whose files were damaged since is named and left out, never read against the defaults.
  std::ofstream(dir / "out/cases/s/normal_stress=80000_seed=1/config.toml", std::ios::app) << "[[[\n";
  std::ofstream(dir / "out/cases/s/normal_stress=160000_seed=2/curves.csv") << "hello world\n";
  const fs::path cut = dir / "out/cases/s/normal_stress=160000_seed=1/curves.csv";
  const std::string whole = read_file(cut);
  std::ofstream(cut) << whole.substr(0, whole.rfind('\n', whole.size() / 2) + 1); // a copy that stopped half way
  const Outcome damaged = run_shearbox(dir.path(), {"report", "out"}, "env -u DISPLAY ");
  ASSERT_EQ(damaged.exit_code, 0) << shown(damaged);
  EXPECT_TRUE(mentions(damaged.err, {"case 0 s/normal_stress=80000_seed=1: its config.toml cannot be read",
                                     "case 3 s/normal_stress=160000_seed=2: its curves.csv cannot be read",
                                     "case 2 s/normal_stress=160000_seed=1: its curves.csv ends at"}))
    << shown(damaged);
  EXPECT_TRUE(mentions(read_file(dir / "out/report/index.html"), {"left out"}));

  // A status.toml whose number was lost is not a 0; a garbled case.toml names its directory; a
  // case left by an earlier study file in the same folder is not pooled with this one's.
  const fs::path status = dir / "out/cases/s/normal_stress=80000_seed=2/status.toml";
  std::string record = read_file(status);
  record = std::regex_replace(record, std::regex("peak_stress_ratio = [^\n]*\n"), "");
  std::ofstream(status) << record;
  std::ofstream(dir / "out/cases/s/normal_stress=160000_seed=1/case.toml") << "index = [[\n";
  const Outcome worse = run_shearbox(dir.path(), {"report", "out"}, "env -u DISPLAY ");
  ASSERT_EQ(worse.exit_code, 0) << shown(worse);
  EXPECT_TRUE(mentions(worse.err, {"case 1 s/normal_stress=80000_seed=2: its status.toml is damaged",
                                   "lacks summary.peak_stress_ratio",
                                   "case 2 s/normal_stress=160000_seed=1: its case.toml cannot be read",
                                   "s/old: it is not a case of the study as last run"}))
    << shown(worse);
}
