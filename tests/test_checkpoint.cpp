// Checkpoints: a run stopped at any point of any stage, saved to a file, read back and continued
// gives the same curves and snapshots to the bit as a run that never stopped; every field of the
// state and the protocol's progress survives the file; a checkpoint of another build, another
// configuration or a damaged file is refused with the reason.
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/hdf5_attributes.hpp"
#include "io/hdf5_errors.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>

using namespace shearbox;
namespace fs = std::filesystem;

namespace
{
/// The quick test box, 1.5 mm of shear: about 100 000 steps over all four stages.
Parameters short_demo()
{
  Parameters p = load_config(std::string(SHEARBOX_SOURCE_DIR) + "/tests/data/quick_box.toml");
  p.set("test.shear_displacement", 0.0015);
  p.set("test.snapshot_displacements", std::vector<double>{0.0, 0.0005, 0.0015});
  p.set("solver.threads", std::int64_t(1));
  return p;
}

class CheckpointTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::random_device random;
    dir_ = fs::temp_directory_path() / ("shearbox_checkpoint_" + std::to_string(random()));
    fs::create_directories(dir_);
  }
  void TearDown() override
  {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  /// `paused` saved to a checkpoint file and read back, ready to continue.
  std::unique_ptr<DirectShearProtocol> through_file(const DirectShearProtocol& paused) const
  {
    const fs::path file = dir_ / "checkpoint.h5";
    write_checkpoint(file, paused.checkpoint());
    return std::make_unique<DirectShearProtocol>(read_checkpoint(file));
  }
  /// `c` written to a file with one dataset removed, as a file of an earlier version (or a
  /// damaged one) would lack it; returns the file.
  fs::path written_without(const RunCheckpoint& c, const char* dataset) const
  {
    const fs::path file = dir_ / "c.h5";
    write_checkpoint(file, c);
    const hdf5::QuietHdf5 quiet;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    f.unlink(dataset);
    return file;
  }
  fs::path dir_;
};

void expect_same_run(const RunResult& a, const RunResult& b)
{
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k)
    for (std::size_t c = 0; c < curve_columns().size(); ++c)
      ASSERT_EQ(curve_column(a.curve[k], c), curve_column(b.curve[k], c))
        << curve_columns()[c].name << " at point " << k;
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k)
  {
    EXPECT_EQ(a.snapshots[k].id, b.snapshots[k].id);
    EXPECT_EQ(a.snapshots[k].position, b.snapshots[k].position);
    EXPECT_EQ(a.snapshots[k].displacement, b.snapshots[k].displacement);
    EXPECT_EQ(a.snapshots[k].normal_force, b.snapshots[k].normal_force);
    EXPECT_EQ(a.snapshots[k].rolling_moment, b.snapshots[k].rolling_moment);
    EXPECT_EQ(a.snapshots[k].bridge_force, b.snapshots[k].bridge_force);
  }
  EXPECT_EQ(a.info.steps, b.info.steps);
  EXPECT_EQ(a.info.preparation_steps, b.info.preparation_steps);
  EXPECT_EQ(a.info.status, b.info.status);
}
} // namespace

TEST_F(CheckpointTest, ARunContinuedFromAFileAtAnyStageEqualsOneThatNeverStopped)
{
  DirectShearProtocol whole(short_demo());
  const RunResult reference = whole.run();
  ASSERT_EQ(reference.info.status, "complete");
  // Stop points inside generation, equilibration, consolidation and shear.
  std::vector<std::int64_t> stops;
  for (Stage s : {Stage::Generation, Stage::Equilibration, Stage::Consolidation, Stage::Shear})
  {
    std::int64_t first = -1, last = -1;
    for (const CurvePoint& c : reference.curve)
      if (c.stage == int(s))
      {
        first = first < 0 ? c.step : first;
        last = c.step;
      }
    ASSERT_GT(last, first) << stage_name(s);
    stops.push_back((first + last) / 2);
    if (s == Stage::Shear) // the run's clock and step count when shear began
    {
      EXPECT_EQ(reference.info.preparation_steps, first);
      EXPECT_GT(reference.info.preparation_seconds, 0.0);
      EXPECT_LT(reference.info.preparation_seconds, reference.info.wall_seconds);
    }
  }
  for (std::int64_t stop : stops)
  {
    DirectShearProtocol first(short_demo());
    const RunResult part = first.run(RunLimit{std::nullopt, stop});
    ASSERT_EQ(part.info.status.rfind("paused", 0), 0u) << part.info.status;
    expect_same_run(reference, through_file(first)->run());
  }
}

TEST_F(CheckpointTest, ARunStoppedWhileTheGapOpensContinuesBitForBit)
{
  Parameters p = short_demo();
  p.set("box.gap", 0.0005);
  DirectShearProtocol whole(p);
  const RunResult reference = whole.run();
  ASSERT_EQ(reference.info.status, "complete");
  // The gap opens between the last point of consolidation and the first of shear.
  std::int64_t consolidated = -1, shear_starts = -1;
  for (const CurvePoint& c : reference.curve)
  {
    if (c.stage == int(Stage::Consolidation))
      consolidated = c.step;
    if (c.stage == int(Stage::Shear) && shear_starts < 0)
      shear_starts = c.step;
  }
  ASSERT_GT(shear_starts - consolidated, 1000); // 0.5 mm at the shear velocity takes steps
  DirectShearProtocol first(p);
  first.run(RunLimit{std::nullopt, (consolidated + shear_starts) / 2});
  ASSERT_GT(first.progress().gap_opened, 0.0);
  ASSERT_LT(first.progress().gap_opened, 0.0005);
  expect_same_run(reference, through_file(first)->run());
}

TEST_F(CheckpointTest, ARunWithAFloatingUpperBoxContinuesBitForBit)
{
  Parameters p = short_demo();
  p.set("box.gap", 0.0005);
  p.set("box.upper_box_mass", 0.5);
  p.set("material.wall_friction", 0.5);
  DirectShearProtocol whole(p);
  const RunResult reference = whole.run();
  ASSERT_EQ(reference.info.status, "complete");
  std::int64_t mid_shear = -1;
  for (const CurvePoint& c : reference.curve)
    if (c.stage == int(Stage::Shear) && c.shear_displacement > 0.0007 && mid_shear < 0)
      mid_shear = c.step;
  DirectShearProtocol first(p);
  first.run(RunLimit{std::nullopt, mid_shear + 77});
  ASSERT_NE(first.progress().upper_box_lift, 0.0005); // the frame has moved
  const auto continued = through_file(first);
  expect_same_run(reference, continued->run());
  EXPECT_EQ(continued->progress().upper_box_lift, whole.progress().upper_box_lift);
}

TEST_F(CheckpointTest, AClumpRunContinuedFromAFileEqualsOneThatNeverStopped)
{
  // Clumps carry an orientation and an angular momentum that lone spheres do not need: a run
  // stopped while they grow and one stopped while shearing both continue bit for bit.
  Parameters p = short_demo();
  p.set("specimen.grain_shape", std::string("clump"));
  DirectShearProtocol whole(p);
  const RunResult reference = whole.run();
  ASSERT_EQ(reference.info.status, "complete");
  ASSERT_TRUE(whole.simulation().has_clumps());
  std::int64_t growing = -1, shearing = -1;
  for (const CurvePoint& c : reference.curve)
  {
    if (c.stage == int(Stage::Generation) && c.step > 1000 && growing < 0)
      growing = c.step + 3;
    if (c.stage == int(Stage::Shear) && c.shear_displacement > 0.0007 && shearing < 0)
      shearing = c.step + 11;
  }
  for (std::int64_t stop : {growing, shearing})
  {
    DirectShearProtocol first(p);
    first.run(RunLimit{std::nullopt, stop});
    const auto continued = through_file(first);
    EXPECT_EQ(continued->simulation().bodies().angular_momentum, first.simulation().bodies().angular_momentum);
    EXPECT_EQ(continued->simulation().bodies().orientation.size(), first.simulation().bodies().size());
    expect_same_run(reference, continued->run());
    EXPECT_EQ(continued->simulation().bodies().orientation[7].coeffs(),
              whole.simulation().bodies().orientation[7].coeffs());
  }
  // A checkpoint of clumps does not continue as a run of spheres.
  DirectShearProtocol first(p);
  first.run(RunLimit{std::nullopt, growing});
  RunCheckpoint c = first.checkpoint();
  c.parameters.set("specimen.grain_shape", std::string("sphere"));
  try
  {
    DirectShearProtocol wrong(std::move(c));
    FAIL() << "a checkpoint of clumps continued as spheres";
  }
  catch (const ResultsFileError& e)
  {
    EXPECT_NE(std::string(e.what()).find("several spheres"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointTest, AStateFromBeforeClumpsReadsItsAngularMomentumAsZero)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 5000});
  const RunCheckpoint c = read_checkpoint(written_without(test.checkpoint(), "/state/bodies/angular_momentum"));
  ASSERT_EQ(c.state.bodies.angular_momentum.size(), c.state.bodies.size());
  for (const Vec3& l : c.state.bodies.angular_momentum)
    EXPECT_EQ(l, Vec3::Zero());
  EXPECT_EQ(c.state.bodies.spin, test.simulation().bodies().spin);
}

TEST_F(CheckpointTest, ARunPausesAfterANamedStage)
{
  DirectShearProtocol test(short_demo());
  const RunResult r = test.run(RunLimit{Stage::Consolidation, std::nullopt});
  EXPECT_EQ(r.info.status, "paused: after consolidation");
  EXPECT_EQ(test.progress().stage, Stage::Shear);
  EXPECT_FALSE(test.progress().stage_entered);
  EXPECT_EQ(r.curve.back().stage, int(Stage::Consolidation));
  EXPECT_EQ(test.result().curve.back().stage, int(Stage::Consolidation));
}

TEST_F(CheckpointTest, EveryFieldSurvivesTheFile)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 60000}); // in the shear stage
  RunCheckpoint c = test.checkpoint();
  ASSERT_EQ(c.progress.stage, Stage::Shear);
  // Values no run would give, so a field read back from its default cannot pass.
  c.state.bodies.orientation[3] = Quat(0.5, 0.5, -0.5, 0.5);
  c.state.bodies.inertia[4] = Vec3(1, 2, 3);

  c.state.walls[2].stiffness_sum = 12345.0;
  c.state.walls[2].contact_count = 77;
  c.progress.pressed_checks = 3;
  c.progress.in_tolerance = 11;
  c.progress.converged = true;
  c.progress.next_record = 0.123;
  c.progress.generation_friction = 0.0421;
  c.progress.porosity_trials = 4;
  c.progress.last_trial_friction = 0.0607;
  c.progress.last_trial_porosity = 0.4712;
  c.progress.protocol_pace = 2.9807;
  const fs::path file = dir_ / "c.h5";
  write_checkpoint(file, c);
  const RunCheckpoint r = read_checkpoint(file);

  c.state.bodies.for_each_field(
    [&](const char* name, const char*, const auto& array)
    {
      r.state.bodies.for_each_field(
        [&](const char* other, const char*, const auto& read)
        {
          if constexpr (std::is_same_v<decltype(array), decltype(read)>)
          {
            if (std::string(name) == other)
            {
              ASSERT_EQ(array.size(), read.size()) << name;
              for (std::size_t i = 0; i < array.size(); ++i)
                if constexpr (std::is_same_v<std::decay_t<decltype(array[0])>, Quat>)
                  ASSERT_EQ(array[i].coeffs(), read[i].coeffs()) << name << " " << i;
                else
                  ASSERT_EQ(array[i], read[i]) << name << " " << i;
            }
          }
        });
    });
  EXPECT_EQ(r.state.spheres.id, c.state.spheres.id);
  EXPECT_EQ(r.state.spheres.radius, c.state.spheres.radius);
  EXPECT_EQ(r.state.spheres.body, c.state.spheres.body);
  EXPECT_EQ(r.state.spheres.offset, c.state.spheres.offset);
  EXPECT_EQ(r.state.time, c.state.time);
  EXPECT_EQ(r.state.step, c.state.step);
  EXPECT_EQ(r.state.next_sphere_id, c.state.next_sphere_id);
  ASSERT_EQ(r.state.walls.size(), c.state.walls.size());
  for (std::size_t w = 0; w < c.state.walls.size(); ++w)
  {
    EXPECT_EQ(r.state.walls[w].name, c.state.walls[w].name);
    EXPECT_EQ(r.state.walls[w].assembly, c.state.walls[w].assembly);
    EXPECT_EQ(r.state.walls[w].origin, c.state.walls[w].origin);
    EXPECT_EQ(r.state.walls[w].edge_u, c.state.walls[w].edge_u);
    EXPECT_EQ(r.state.walls[w].edge_v, c.state.walls[w].edge_v);
    EXPECT_EQ(r.state.walls[w].velocity, c.state.walls[w].velocity);
    EXPECT_EQ(r.state.walls[w].force, c.state.walls[w].force);
    EXPECT_EQ(r.state.walls[w].stiffness_sum, c.state.walls[w].stiffness_sum);
    EXPECT_EQ(r.state.walls[w].contact_count, c.state.walls[w].contact_count);
  }
  // The contacts with state, in the same order with the same history.
  for (auto table : {&ContactStore::pairs, &ContactStore::walls})
  {
    const auto a = (c.state.contacts.*table).entries_with_state();
    const auto b = (r.state.contacts.*table).entries_with_state();
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 50u);
    for (std::size_t k = 0; k < a.size(); ++k)
    {
      EXPECT_EQ(a[k].first, b[k].first);
      EXPECT_EQ(a[k].second, b[k].second);
      EXPECT_EQ(a[k].touching, b[k].touching);
      EXPECT_EQ(a[k].history.shear_force, b[k].history.shear_force);
      EXPECT_EQ(a[k].history.rolling_moment, b[k].history.rolling_moment);
    }
  }
  ProtocolProgress x = c.progress, y = r.progress;
  x.for_each_field(
    [&](const char* name, const auto& value)
    {
      y.for_each_field(
        [&](const char* other, const auto& read)
        {
          if constexpr (std::is_same_v<decltype(value), decltype(read)>)
          {
            if (std::string(name) == other)
            {
              EXPECT_TRUE(value == read) << name;
            }
          }
        });
    });
  EXPECT_EQ(r.result.info.time_step, c.result.info.time_step);
  expect_same_run(r.result, c.result);
  EXPECT_TRUE(differing_parameters(r.parameters, c.parameters).empty());
}

TEST_F(CheckpointTest, ACheckpointOfAnotherBuildIsRefused)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 2000});
  const fs::path file = dir_ / "c.h5";
  write_checkpoint(file, test.checkpoint());
  {
    const hdf5::QuietHdf5 quiet;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    f.removeAttr("engine_digest");
    hdf5::write_text_attr(f, "engine_digest", "0123456789abcdef");
  }
  try
  {
    read_checkpoint(file);
    FAIL() << "accepted a checkpoint of another build";
  }
  catch (const ResultsFileError& e)
  {
    EXPECT_NE(std::string(e.what()).find("another build"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0123456789ab"), std::string::npos) << e.what();
  }
  // What it recorded can still be read (shearbox info), with the reason it cannot be continued.
  const CheckpointRecord record = read_checkpoint_record(file);
  EXPECT_NE(record.other_build.find("0123456789ab"), std::string::npos) << record.other_build;
  EXPECT_EQ(record.recorded.curve.size(), test.checkpoint().result.curve.size());
  EXPECT_EQ(record.progress.stage, test.progress().stage);
  EXPECT_TRUE(differing_parameters(record.recorded.parameters, test.checkpoint().parameters).empty());
}

TEST_F(CheckpointTest, DamagedOrForeignFilesAreRefusedWithTheReason)
{
  const fs::path missing = dir_ / "none.h5";
  EXPECT_THROW(read_checkpoint(missing), ResultsFileError);
  const fs::path text = dir_ / "text.h5";
  std::ofstream(text) << "not hdf5";
  try
  {
    read_checkpoint(text);
    FAIL();
  }
  catch (const ResultsFileError& e)
  {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 2000});
  const fs::path file = dir_ / "c.h5";
  write_checkpoint(file, test.checkpoint());
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_THROW(read_checkpoint(file), ResultsFileError);
}

TEST_F(CheckpointTest, ARunOfTwoThousandGrainsContinuesOnAnotherThreadCountBitForBit)
{
  // Above ThreadPool::min_parallel, so the continued run really splits the sweep between threads.
  Parameters p;
  p.set("box.length", 0.02);
  p.set("box.width", 0.02);
  p.set("specimen.growth_steps", std::int64_t(2000));
  p.set("test.normal_stress", 100e3);
  p.set("solver.threads", std::int64_t(1));
  const std::int64_t stop = 3000, end = 6000;
  DirectShearProtocol whole(p);
  whole.run(RunLimit{std::nullopt, end});
  ASSERT_GT(whole.simulation().spheres().size(), 2048u);
  DirectShearProtocol first(p);
  first.run(RunLimit{std::nullopt, stop});
  write_checkpoint(dir_ / "c.h5", first.checkpoint());
  RunCheckpoint loaded = read_checkpoint(dir_ / "c.h5");
  loaded.parameters.set("solver.threads", std::int64_t(2));
  DirectShearProtocol continued(std::move(loaded));
  EXPECT_EQ(continued.simulation().thread_count(), 2u);
  continued.run(RunLimit{std::nullopt, end});
  EXPECT_EQ(continued.simulation().bodies().position, whole.simulation().bodies().position);
  EXPECT_EQ(continued.simulation().bodies().spin, whole.simulation().bodies().spin);
}

namespace
{
/// Writes a checkpoint, then damages one dataset of it (replaced by `values`) and returns the
/// reader's message.
template <class T>
std::string refusal(const fs::path& file, const RunCheckpoint& c, const std::string& dataset,
                    const std::vector<T>& values, const H5::PredType& type)
{
  write_checkpoint(file, c);
  {
    const hdf5::QuietHdf5 quiet;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    const H5::DataSet d = f.openDataSet(dataset);
    d.write(values.data(), type);
  }
  try
  {
    read_checkpoint(file);
  }
  catch (const ResultsFileError& e)
  {
    return e.what();
  }
  try
  {
    DirectShearProtocol test(read_checkpoint(file));
  }
  catch (const ResultsFileError& e)
  {
    return e.what();
  }
  return "accepted";
}
} // namespace

TEST_F(CheckpointTest, DamagedFieldsAreRefusedNamingWhatIsWrong)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 60000}); // shearing
  const RunCheckpoint c = test.checkpoint();
  const std::size_t n = c.state.spheres.size();
  const fs::path file = dir_ / "c.h5";
  auto with = [](auto v, std::size_t at, auto value)
  {
    v[at] = value;
    return v;
  };
  std::vector<double> radius = c.state.spheres.radius;
  EXPECT_NE(refusal(file, c, "/state/spheres/radius", with(radius, 3, std::nan("")), H5::PredType::NATIVE_DOUBLE)
              .find("spheres/radius row 3 is not a finite positive value"),
            std::string::npos);
  EXPECT_NE(refusal(file, c, "/state/spheres/radius", with(radius, 3, -1e-3), H5::PredType::NATIVE_DOUBLE)
              .find("finite positive"),
            std::string::npos);
  std::vector<std::uint32_t> body = c.state.spheres.body;
  EXPECT_NE(refusal(file, c, "/state/spheres/body", with(body, 5, std::uint32_t(n + 7)), H5::PredType::NATIVE_UINT32)
              .find("belongs to body"),
            std::string::npos);
  std::vector<std::uint32_t> id = c.state.spheres.id;
  EXPECT_NE(refusal(file, c, "/state/spheres/id", with(id, 5, id[4]), H5::PredType::NATIVE_UINT32)
              .find("repeated"),
            std::string::npos);
  std::vector<double> positions;
  for (const Vec3& x : c.state.bodies.position)
    positions.insert(positions.end(), x.data(), x.data() + 3);
  EXPECT_NE(refusal(file, c, "/state/bodies/position", with(positions, 7, std::numeric_limits<double>::infinity()),
                    H5::PredType::NATIVE_DOUBLE)
              .find("bodies/position row 2"),
            std::string::npos);
  // Another box: a checkpoint whose wall is not the box of its parameters.
  RunCheckpoint other = c;
  other.state.walls[2].name = "somewhere";
  write_checkpoint(file, other);
  try
  {
    DirectShearProtocol t(read_checkpoint(file));
    FAIL() << "accepted a wall of another box";
  }
  catch (const ResultsFileError& e)
  {
    EXPECT_NE(std::string(e.what()).find("wall 2 is 'somewhere'"), std::string::npos) << e.what();
  }
  // A time step beyond the critical one.
  other = c;
  other.result.info.time_step = 2.0 * other.result.info.critical_time_step;
  write_checkpoint(file, other);
  EXPECT_THROW(DirectShearProtocol(read_checkpoint(file)), ResultsFileError);
  // The untouched checkpoint is still accepted.
  write_checkpoint(file, c);
  EXPECT_NO_THROW(DirectShearProtocol(read_checkpoint(file)));
}

TEST_F(CheckpointTest, AHistoryFieldAddedLaterReadsAsZeroWhereAnOriginalOneIsRequired)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 60000}); // shearing
  const RunCheckpoint c = test.checkpoint();
  // A file from before the capillary bridge existed: every pair reads without a bridge.
  const fs::path file = written_without(c, "/state/contacts/pairs/capillary_bridge");
  const std::vector<ContactEntry> kept = read_checkpoint(file).state.contacts.pairs.entries_with_state();
  const std::vector<ContactEntry> saved = c.state.contacts.pairs.entries_with_state();
  ASSERT_EQ(kept.size(), saved.size());
  ASSERT_GT(kept.size(), 0u);
  for (std::size_t k = 0; k < kept.size(); ++k)
  {
    EXPECT_EQ(kept[k].history.capillary_bridge, 0.0);
    EXPECT_EQ(kept[k].history.shear_force, saved[k].history.shear_force);
  }
  // A file without the shear springs is damaged.
  written_without(c, "/state/contacts/pairs/shear_force");
  try
  {
    read_checkpoint(file);
    FAIL() << "a checkpoint without shear forces was accepted";
  }
  catch (const ResultsFileError& e)
  {
    EXPECT_NE(std::string(e.what()).find("shear_force"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointTest, ProgressOfThePorosityControlIsOptionalInOlderFiles)
{
  DirectShearProtocol test(short_demo());
  test.run(RunLimit{std::nullopt, 60000});
  const fs::path file = dir_ / "c.h5";
  write_checkpoint(file, test.checkpoint());
  {
    const hdf5::QuietHdf5 quiet;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    H5::Group progress = f.openGroup("progress");
    for (const char* name : {"generation_friction", "porosity_trials", "last_trial_friction",
                             "last_trial_porosity", "protocol_pace"})
      progress.removeAttr(name);
  }
  RunCheckpoint c = read_checkpoint(file);
  EXPECT_EQ(c.progress.generation_friction, -1.0);
  EXPECT_EQ(c.progress.porosity_trials, 0);
  EXPECT_EQ(c.progress.protocol_pace, 1.0); // runs before the pace ran at its reference step
  // Such a run packs at the parameter's generation friction, as it did before.
  DirectShearProtocol continued(std::move(c));
  EXPECT_EQ(continued.progress().generation_friction,
            short_demo().real("specimen.generation_friction"));
  // An original field stays required.
  {
    const hdf5::QuietHdf5 quiet;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    f.openGroup("progress").removeAttr("pressed_checks");
  }
  EXPECT_THROW(read_checkpoint(file), ResultsFileError);
}

TEST(CheckpointParameters, OnlyKeysThatChangeNoResultMayDiffer)
{
  Parameters a, b;
  b.set("solver.threads", std::int64_t(7));
  b.set("output.checkpoint_interval", 10.0);
  EXPECT_TRUE(differing_parameters(a, b).empty());
  b.set("material.friction", 0.5);
  const auto d = differing_parameters(a, b);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0], "material.friction: 0.3 -> 0.5");
}
