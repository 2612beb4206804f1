// Results file: HDF5 round trip, atomic writing, overwrite rule, damaged files, the CSV curves and
// several writers and readers in one process.
#include "io/hdf5_attributes.hpp"
#include "io/results_file.hpp"
#include "util/error.hpp"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <barrier>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;

/// A fresh directory per test, removed afterwards.
class ResultsFileTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device random;
    dir_ = fs::temp_directory_path() /
           (std::string("shearbox_") + info->name() + "_" + std::to_string(random()));
    fs::create_directories(dir_);
    H5::Exception::dontPrint(); // the tests below damage files on purpose
  }
  void TearDown() override
  {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  [[nodiscard]] fs::path file(const std::string& name) const { return dir_ / name; }

  /// Names in the test directory that look like leftover temporary files.
  [[nodiscard]] std::vector<std::string> partial_files() const
  {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_))
      if (entry.path().filename().string().find(".partial") != std::string::npos)
        names.push_back(entry.path().filename().string());
    return names;
  }

  fs::path dir_;
};

std::string read_bytes(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}

void write_bytes(const fs::path& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string error_message(const std::function<void()>& action)
{
  try
  {
    action();
  }
  catch (const ResultsFileError& error)
  {
    return error.what();
  }
  ADD_FAILURE() << "expected a ResultsFileError";
  return {};
}

const ParameterSpec* first_spec(ParameterType type)
{
  for (const ParameterSpec& spec : parameter_table())
    if (spec.type == type)
      return &spec;
  return nullptr;
}

/// Parameters with one value of every type present in the table changed from its default.
Parameters changed_parameters()
{
  Parameters parameters;
  if (const auto* spec = first_spec(ParameterType::Real))
    parameters.set(
      spec->key,
      std::clamp(std::get<double>(spec->default_value) * 1.5 + 0.125, spec->min, spec->max));
  if (const auto* spec = first_spec(ParameterType::Integer))
  {
    const auto value = std::get<std::int64_t>(spec->default_value);
    parameters.set(spec->key, static_cast<double>(value) + 1 <= spec->max ? value + 1 : value - 1);
  }
  if (const auto* spec = first_spec(ParameterType::Boolean))
    parameters.set(spec->key, !std::get<bool>(spec->default_value));
  for (const ParameterSpec& spec : parameter_table())
    if (spec.type == ParameterType::Text && spec.choices.size() > 1)
    {
      parameters.set(spec.key,
                     spec.choices.back() != std::get<std::string>(spec.default_value)
                       ? spec.choices.back()
                       : spec.choices.front());
      break;
    }
  if (const auto* spec = first_spec(ParameterType::RealList))
    parameters.set(spec->key, std::vector<double>{}); // an empty list must round-trip too
  return parameters;
}

Vec3 vec(double x, double y, double z)
{
  return Vec3(x, y, z);
}

/// A small snapshot: 5 particles, `contacts` particle contacts (0 to 3) and 2 wall contacts.
Snapshot make_snapshot(const std::string& stage, std::int64_t step, std::size_t contacts)
{
  Snapshot s;
  s.stage = stage;
  s.step = step;
  s.time = 1.25e-3 * static_cast<double>(step);
  s.shear_displacement = 2.5e-4 * static_cast<double>(step % 7);
  for (int i = 0; i < 5; ++i)
  {
    const double t = 0.1 * i + static_cast<double>(step) * 1e-6;
    s.position.push_back(vec(0.01 * i, 0.02 + t, 0.003 * i * i));
    s.radius.push_back(6e-4 + 1e-5 * i);
    s.id.push_back(100 + i);
    s.velocity.push_back(vec(-t, 2 * t, 1e-9));
    s.spin.push_back(vec(i, -i, 0.5));
    s.displacement.push_back(vec(1e-7 * i, 0.0, -1e-6));
  }
  if (contacts > 0) // grains of two spheres (clumps) in one snapshot, lone spheres in the other
    s.grain = {100, 100, 102, 102, 104};
  const std::array<std::int32_t, 2> pairs[3] = { { 0, 1 }, { 1, 2 }, { 3, 4 } };
  for (std::size_t c = 0; c < contacts; ++c)
  {
    const auto x = static_cast<double>(c);
    s.contact_pair.push_back(pairs[c]);
    s.contact_point.push_back(vec(0.005 * x, 0.02, 0.001));
    s.contact_normal.push_back(vec(1, 0, 0));
    s.normal_force.push_back(1.5 + x);
    s.shear_force.push_back(vec(0.1, -0.2, 0.3 * x));
    s.rolling_moment.push_back(vec(1e-6, 2e-6, -3e-6));
    s.bridge_force.push_back(c % 2 ? 0.0 : 2e-4 * (x + 1));
  }
  s.wall_contact = { { 0, 0 }, { 4, 2 } };
  s.wall_normal_force = { 0.75, 12.5 };
  s.walls = { { "floor", vec(0, 0, 0), vec(0.06, 0, 0), vec(0, 0.06, 0) },
              { "cap", vec(0, 0, 0.024), vec(0.06, 0, 0), vec(0, 0.06, 0) },
              { "lower_left", vec(0, 0, 0), vec(0, 0.06, 0), vec(0, 0, 0.012) } };
  return s;
}

CurvePoint make_point(std::int64_t step, int stage)
{
  CurvePoint p;
  for (std::size_t c = 0; c < curve_columns().size(); ++c)
    set_curve_column(p, c, 0.001 * static_cast<double>(c + 1) * static_cast<double>(step + 3));
  p.step = step;
  p.stage = stage;
  p.shear_displacement = 1e-4 * static_cast<double>(step); // m
  p.shear_stress = 85e3 + static_cast<double>(step);       // Pa
  p.normal_stress = 160e3;                                 // Pa
  p.vertical_displacement = -2e-5;                         // m
  return p;
}

RunResult make_result()
{
  RunResult result;
  result.parameters = changed_parameters();
  result.info = {
    "0.1.0-test", "complete", "2024-05-01T12:00:00Z", 5, 1.5e-7, 5e-7, 1.0, 2, 12.5, 4321,
    0.0241,       3.3e-5,          4.25,    1234,
    "porosity 0.4301 at generation friction 0.12, below the target 0.444 - 0.005\nconsolidation did not converge"
  };
  for (int i = 0; i < 8; ++i)
    result.curve.push_back(make_point(100 * i, std::min(i / 2, 3)));
  result.snapshots.push_back(make_snapshot("shear", 400, 3));
  result.snapshots.push_back(make_snapshot("shear", 700, 0)); // no contacts at all
  result.snapshots.back().wall_contact.clear();
  result.snapshots.back().wall_normal_force.clear();
  return result;
}

void expect_same(const RunInfo& a, const RunInfo& b)
{
  EXPECT_EQ(a.shearbox_version, b.shearbox_version);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.created, b.created);
  EXPECT_EQ(a.particle_count, b.particle_count);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.critical_time_step, b.critical_time_step);
  EXPECT_EQ(a.density_scale, b.density_scale);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.wall_seconds, b.wall_seconds);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.specimen_height, b.specimen_height);
  EXPECT_EQ(a.solid_volume, b.solid_volume);
  EXPECT_EQ(a.preparation_seconds, b.preparation_seconds);
  EXPECT_EQ(a.preparation_steps, b.preparation_steps);
  EXPECT_EQ(a.warnings, b.warnings);
}

void expect_same(const Snapshot& a, const Snapshot& b)
{
  EXPECT_EQ(a.stage, b.stage);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.shear_displacement, b.shear_displacement);
  EXPECT_EQ(a.id, b.id);
  EXPECT_TRUE(a.position == b.position);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_TRUE(a.velocity == b.velocity);
  EXPECT_TRUE(a.spin == b.spin);
  EXPECT_TRUE(a.displacement == b.displacement);
  EXPECT_EQ(a.grain, b.grain);
  EXPECT_EQ(a.contact_pair, b.contact_pair);
  EXPECT_TRUE(a.contact_point == b.contact_point);
  EXPECT_TRUE(a.contact_normal == b.contact_normal);
  EXPECT_EQ(a.normal_force, b.normal_force);
  EXPECT_TRUE(a.shear_force == b.shear_force);
  EXPECT_TRUE(a.rolling_moment == b.rolling_moment);
  EXPECT_EQ(a.bridge_force, b.bridge_force);
  EXPECT_EQ(a.wall_contact, b.wall_contact);
  EXPECT_EQ(a.wall_normal_force, b.wall_normal_force);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t w = 0; w < a.walls.size(); ++w)
  {
    EXPECT_EQ(a.walls[w].name, b.walls[w].name);
    EXPECT_TRUE(a.walls[w].origin == b.walls[w].origin);
    EXPECT_TRUE(a.walls[w].edge_u == b.walls[w].edge_u);
    EXPECT_TRUE(a.walls[w].edge_v == b.walls[w].edge_v);
  }
}

void expect_same(const RunResult& a, const RunResult& b)
{
  EXPECT_TRUE(a.parameters.values() == b.parameters.values());
  expect_same(a.info, b.info);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i)
    for (std::size_t c = 0; c < curve_columns().size(); ++c)
      EXPECT_EQ(curve_column(a.curve[i], c), curve_column(b.curve[i], c))
        << "point " << i << ", column " << curve_columns()[c].name;
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t i = 0; i < a.snapshots.size(); ++i)
  {
    SCOPED_TRACE("snapshot " + std::to_string(i));
    expect_same(a.snapshots[i], b.snapshots[i]);
  }
}

TEST(CurvePoint, ColumnsCoverEveryFieldInOrder)
{
  const std::vector<std::string> expected = { "step",
                                              "time",
                                              "stage",
                                              "shear_displacement",
                                              "shear_stress",
                                              "normal_stress",
                                              "vertical_displacement",
                                              "shear_strain",
                                              "volumetric_strain",
                                              "porosity",
                                              "coordination_number",
                                              "unbalanced_ratio",
                                              "kinetic_energy",
                                              "cap_height",
                                              "lower_box_shear_stress",
                                              "escaped_grains" };
  ASSERT_EQ(curve_columns().size(), expected.size());
  CurvePoint point;
  for (std::size_t c = 0; c < expected.size(); ++c)
  {
    EXPECT_EQ(curve_columns()[c].name, expected[c]);
    EXPECT_STRNE(curve_columns()[c].unit, "");
    set_curve_column(point, c, static_cast<double>(c + 1));
  }
  // Each index reaches its own field.
  EXPECT_EQ(point.step, 1);
  EXPECT_EQ(point.stage, 3);
  EXPECT_EQ(point.shear_stress, 5.0);
  EXPECT_EQ(point.lower_box_shear_stress, 15.0);
  EXPECT_EQ(point.escaped_grains, 16);
  EXPECT_EQ(curve_columns()[4].unit, std::string("Pa"));
  EXPECT_EQ(stage_names(),
            (std::vector<std::string>{ "generation", "equilibration", "consolidation", "shear" }));
}

TEST_F(ResultsFileTest, RoundTripIsEqualFieldByField)
{
  const RunResult written = make_result();
  ASSERT_FALSE(written.parameters.values() == Parameters().values()); // something to carry
  const fs::path path = file("results.h5");
  write_results(path, written, false);
  const RunResult read = read_results(path);
  expect_same(written, read);
  EXPECT_TRUE(partial_files().empty());
}

TEST_F(ResultsFileTest, EmptyRunRoundTrips)
{
  RunResult written; // no curve, no snapshots
  const fs::path path = file("empty.h5");
  write_results(path, written, false);
  expect_same(written, read_results(path));
}

TEST_F(ResultsFileTest, RefusedOverwriteLeavesTheFileUntouched)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  const std::string before = read_bytes(path);
  RunResult other = make_result();
  other.info.status = "interrupted";
  const std::string message = error_message([&] { write_results(path, other, false); });
  EXPECT_NE(message.find(path.string() + " already exists"), std::string::npos) << message;
  EXPECT_NE(message.find("--overwrite"), std::string::npos) << message;
  EXPECT_EQ(read_bytes(path), before);
  EXPECT_TRUE(partial_files().empty());
}

TEST_F(ResultsFileTest, OverwriteReplacesTheFile)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  RunResult other = make_result();
  other.info.status = "failed: energy blow-up";
  other.snapshots.pop_back();
  write_results(path, other, true);
  const RunResult read = read_results(path);
  EXPECT_EQ(read.info.status, "failed: energy blow-up");
  EXPECT_EQ(read.snapshots.size(), 1U);
  EXPECT_TRUE(partial_files().empty());
}

TEST_F(ResultsFileTest, InconsistentSnapshotIsRefusedBeforeWriting)
{
  RunResult result = make_result();
  result.snapshots[1].velocity.pop_back();
  const fs::path path = file("results.h5");
  const std::string message = error_message([&] { write_results(path, result, false); });
  EXPECT_NE(message.find("velocity"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(partial_files().empty());
}

TEST_F(ResultsFileTest, MissingDirectoryIsAnError)
{
  const fs::path path = file("no_such_dir") / "results.h5";
  const std::string message = error_message([&] { write_results(path, make_result(), false); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

TEST_F(ResultsFileTest, TruncatedFileIsAnError)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  const std::string bytes = read_bytes(path);
  const fs::path truncated = file("truncated.h5");
  write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
  const std::string message = error_message([&] { read_results(truncated); });
  EXPECT_NE(message.find(truncated.string()), std::string::npos) << message;
}

TEST_F(ResultsFileTest, TextFileIsNotHdf5)
{
  const fs::path path = file("results.h5");
  write_bytes(path, "shear_displacement_mm,shear_stress_kPa\n0,0\n");
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("HDF5"), std::string::npos) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

TEST_F(ResultsFileTest, MissingFileNamesThePath)
{
  const fs::path path = file("nothing_here.h5");
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;
}

TEST_F(ResultsFileTest, ForeignHdf5FileIsNotAResultsFile)
{
  const fs::path path = file("other.h5");
  {
    H5::H5File other(path.string(), H5F_ACC_TRUNC);
    other.createGroup("data");
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("not a shearbox results file"), std::string::npos) << message;

  { // a format attribute as h5py writes it: variable-length string
    H5::H5File other(path.string(), H5F_ACC_RDWR);
    const H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
    other.createAttribute("format", text, H5S_SCALAR).write(text, std::string("netcdf-like"));
  }
  const std::string second = error_message([&] { read_results(path); });
  EXPECT_NE(second.find("format is 'netcdf-like'"), std::string::npos) << second;
}

TEST_F(ResultsFileTest, UnknownKeysAreIgnoredAndMissingKeysKeepTheirDefaults)
{
  const ParameterSpec* removed = first_spec(ParameterType::Real);
  const ParameterSpec* kept = first_spec(ParameterType::Integer);
  ASSERT_NE(removed, nullptr);
  ASSERT_NE(kept, nullptr);
  const RunResult written = make_result();
  ASSERT_NE(written.parameters.value(removed->key), removed->default_value);
  const fs::path path = file("results.h5");
  write_results(path, written, false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    H5::Group parameters = h5.openGroup("parameters");
    parameters.removeAttr(removed->key);
    const double value = 1.0;
    parameters.createAttribute("future.option", H5::PredType::NATIVE_DOUBLE, H5S_SCALAR)
      .write(H5::PredType::NATIVE_DOUBLE, &value);
  }
  const RunResult read = read_results(path);
  EXPECT_EQ(read.parameters.value(removed->key), removed->default_value);
  EXPECT_EQ(read.parameters.value(kept->key), written.parameters.value(kept->key));
}

TEST_F(ResultsFileTest, AColumnAddedLaterReadsAsZeroWhereAnOriginalOneIsRequired)
{
  const fs::path path = file("results.h5");
  RunResult written = make_result();
  for (CurvePoint& c : written.curve)
    c.escaped_grains = 7;
  write_results(path, written, false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("series").unlink("escaped_grains"); // a file from before the column existed
  }
  const RunResult read = read_results(path);
  ASSERT_EQ(read.curve.size(), written.curve.size());
  for (const CurvePoint& c : read.curve)
    EXPECT_EQ(c.escaped_grains, 0);
  EXPECT_EQ(read.curve.back().shear_stress, written.curve.back().shear_stress);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("series").unlink("porosity");
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("porosity"), std::string::npos) << message;
}

TEST_F(ResultsFileTest, AFileFromBeforeThePreparationTimeReadsItAsZero)
{
  const fs::path path = file("results.h5");
  const RunResult written = make_result();
  write_results(path, written, false);
  ASSERT_EQ(read_results(path).info.preparation_steps, 1234);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("run").removeAttr("preparation_seconds");
    h5.openGroup("run").removeAttr("preparation_steps");
    h5.openGroup("run").removeAttr("warnings");
  }
  const RunResult read = read_results(path);
  EXPECT_EQ(read.info.preparation_seconds, 0.0);
  EXPECT_EQ(read.info.preparation_steps, 0);
  EXPECT_EQ(read.info.warnings, ""); // a file from before warnings were kept warned of nothing
  EXPECT_EQ(read.info.steps, written.info.steps);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("run").removeAttr("steps"); // an original attribute stays required
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("steps"), std::string::npos) << message;
}

TEST_F(ResultsFileTest, ASnapshotWithoutBridgeForcesReadsAsDryContacts)
{
  const fs::path path = file("results.h5");
  const RunResult written = make_result();
  write_results(path, written, false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("snapshots/0000/contacts").unlink("bridge_force"); // before the cohesion slot
  }
  const RunResult read = read_results(path);
  ASSERT_GT(read.snapshots[0].contact_pair.size(), 1u);
  EXPECT_EQ(read.snapshots[0].bridge_force,
            std::vector<double>(read.snapshots[0].contact_pair.size(), 0.0));
  EXPECT_EQ(read.snapshots[1].bridge_force, written.snapshots[1].bridge_force);
}

TEST_F(ResultsFileTest, SeriesOfDifferentLengthsAreAnError)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    H5::Group series = h5.openGroup("series");
    series.unlink("porosity");
    const hsize_t dims[1] = { 3 };
    const double values[3] = { 0.4, 0.4, 0.4 };
    series.createDataSet("porosity", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
      .write(values, H5::PredType::NATIVE_DOUBLE);
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("porosity"), std::string::npos) << message;
}

TEST_F(ResultsFileTest, ANumberNoRunWritesIsADamagedFile)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  const std::size_t n = read_results(path).curve.size();
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    H5::Group series = h5.openGroup("series");
    std::vector<double> values(n, 0.1);
    values[1] = std::nan("");
    series.unlink("vertical_displacement");
    const hsize_t dims[1] = { n };
    series.createDataSet("vertical_displacement", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
      .write(values.data(), H5::PredType::NATIVE_DOUBLE);
    H5::Group particles = h5.openGroup("snapshots/0001/particles");
    const hsize_t count[1] = { 5 };
    const double radii[5] = { 1e-3, 1e-3, -1e-3, 1e-3, 1e-3 };
    particles.unlink("radius");
    particles.createDataSet("radius", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, count))
      .write(radii, H5::PredType::NATIVE_DOUBLE);
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("is not a finite number"), std::string::npos) << message;
  EXPECT_NE(message.find("vertical_displacement[1]"), std::string::npos) << message;
  // The series mended, the snapshot's negative radius is what is left.
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    H5::Group series = h5.openGroup("series");
    std::vector<double> values(n, 0.1);
    series.unlink("vertical_displacement");
    const hsize_t dims[1] = { n };
    series.createDataSet("vertical_displacement", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
      .write(values.data(), H5::PredType::NATIVE_DOUBLE);
  }
  const std::string radius = error_message([&] { read_results(path); });
  EXPECT_NE(radius.find("particles/radius[2]"), std::string::npos) << radius;
}

TEST_F(ResultsFileTest, SnapshotArrayOfWrongLengthIsAnError)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    H5::Group particles = h5.openGroup("snapshots/0001/particles");
    particles.unlink("radius");
    const hsize_t dims[1] = { 4 }; // one fewer than the 5 particles
    const double radii[4] = { 1e-3, 1e-3, 1e-3, 1e-3 };
    particles.createDataSet("radius", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
      .write(radii, H5::PredType::NATIVE_DOUBLE);
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("/snapshots/0001"), std::string::npos) << message;
}

TEST_F(ResultsFileTest, ASnapshotWithANaNTimeOrOutOfOrderIsAnError)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  const auto with_attribute = [&](const char* snapshot, const char* name, double value)
  {
    const fs::path changed = file(std::string("changed_") + name + ".h5");
    fs::copy_file(path, changed, fs::copy_options::overwrite_existing);
    {
      H5::H5File h5(changed.string(), H5F_ACC_RDWR);
      H5::Group g = h5.openGroup(std::string("snapshots/") + snapshot);
      g.removeAttr(name);
      if (std::string(name) == "step")
        hdf5::write_int_attr(g, name, std::int64_t(value));
      else
        hdf5::write_real_attr(g, name, value);
    }
    return error_message([&] { read_results(changed); });
  };
  const std::string nan = with_attribute("0001", "shear_displacement", std::nan(""));
  EXPECT_NE(nan.find("/snapshots/0001"), std::string::npos) << nan;
  EXPECT_NE(nan.find("shear_displacement"), std::string::npos) << nan;
  const std::string order = with_attribute("0000", "step", 1e6); // later than snapshot 0001's 700
  EXPECT_NE(order.find("out of order"), std::string::npos) << order;
  EXPECT_NE(order.find("/snapshots/0001 (step 700"), std::string::npos) << order;
  EXPECT_NO_THROW(read_results(path));
  // Nor is such a file ever written.
  RunResult swapped = make_result();
  std::swap(swapped.snapshots[0], swapped.snapshots[1]);
  const std::string refused = error_message([&] { write_results(file("swapped.h5"), swapped, false); });
  EXPECT_NE(refused.find("out of order"), std::string::npos) << refused;
  EXPECT_FALSE(fs::exists(file("swapped.h5")));
}

TEST_F(ResultsFileTest, MissingDatasetIsAnError)
{
  const fs::path path = file("results.h5");
  write_results(path, make_result(), false);
  {
    H5::H5File h5(path.string(), H5F_ACC_RDWR);
    h5.openGroup("snapshots/0000/contacts").unlink("normal");
  }
  const std::string message = error_message([&] { read_results(path); });
  EXPECT_NE(message.find("/snapshots/0000/contacts/normal"), std::string::npos) << message;
}

/// Runs `body(0)` ... `body(count - 1)` on threads of their own that start together, and returns
/// the most of them ever inside `body` at once: at least 2 shows that the calls overlapped.
int run_together(int count, const std::function<void(int)>& body)
{
  std::barrier start(count);
  std::atomic<int> inside{ 0 };
  std::atomic<int> most_inside{ 0 };
  std::vector<std::thread> threads;
  for (int t = 0; t < count; ++t)
    threads.emplace_back(
      [&, t]
      {
        start.arrive_and_wait();
        const int now = ++inside;
        for (int seen = most_inside; now > seen && !most_inside.compare_exchange_weak(seen, now);)
        {
        }
        try
        {
          body(t);
        }
        catch (const std::exception& error) // a thread must not end the test program
        {
          ADD_FAILURE() << "thread " << t << ": " << error.what();
        }
        --inside;
      });
  for (std::thread& thread : threads)
    thread.join();
  return most_inside;
}

TEST_F(ResultsFileTest, ThreadsWriteAndReadAtOnceWithTheirOwnErrors)
{
  const fs::path damaged = file("damaged.h5");
  write_results(damaged, make_result(), false);
  const std::string bytes = read_bytes(damaged);
  write_bytes(damaged, bytes.substr(0, bytes.size() / 2));
  const std::string damaged_message = error_message([&] { read_results(damaged); });
  // HDF5's innermost reason, not just the call that failed ("H5Fopen failed").
  ASSERT_NE(damaged_message.find("truncated file: eof = "), std::string::npos) << damaged_message;

  constexpr int writers = 4;
  constexpr int rounds = 8;
  std::vector<RunResult> written(writers, make_result());
  for (int w = 0; w < writers; ++w)
  {
    written[w].info.status = "writer " + std::to_string(w);
    written[w].snapshots.resize(static_cast<std::size_t>(w % 3)); // files of different sizes
  }
  std::atomic<int> writers_done{ 0 };
  std::atomic<int> damaged_reads{ 0 };
  const auto write_and_read_back = [&](int w)
  {
    const fs::path path = file("results_" + std::to_string(w) + ".h5");
    for (int round = 0; round < rounds; ++round)
    {
      SCOPED_TRACE("writer " + std::to_string(w) + ", round " + std::to_string(round));
      try
      {
        write_results(path, written[w], true);
        expect_same(written[w], read_results(path));
      }
      catch (const ResultsFileError& error) // caught here, so that the reader's loop ends
      {
        ADD_FAILURE() << error.what();
      }
    }
    ++writers_done;
  };
  const auto read_damaged_while_they_write = [&]
  {
    while (writers_done < writers || damaged_reads == 0)
    {
      EXPECT_EQ(error_message([&] { read_results(damaged); }), damaged_message);
      ++damaged_reads;
    }
  };
  ::testing::internal::CaptureStderr(); // new threads start with HDF5's printing handler
  const int most_at_once = run_together(writers + 1,
                                        [&](int t)
                                        {
                                          if (t < writers)
                                            write_and_read_back(t);
                                          else
                                            read_damaged_while_they_write();
                                        });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_GE(most_at_once, 2) << "the threads never overlapped, so this test showed nothing";
  EXPECT_TRUE(partial_files().empty());
}

TEST_F(ResultsFileTest, TwoWritersOfOneTargetLeaveOneCompleteFile)
{
  const fs::path path = file("results.h5");
  RunResult before = make_result();
  write_results(path, before, false);
  std::array<RunResult, 2> writers = { make_result(), make_result() };
  writers[0].info.status = "writer 0";
  writers[1].info.status = "writer 1";
  writers[1].snapshots.pop_back();
  // Whatever a reader finds at `path` while they write must be one complete result.
  const auto expect_complete = [&](const RunResult& read)
  {
    for (const RunResult* candidate : { &before, &writers[0], &writers[1] })
      if (read.info.status == candidate->info.status)
      {
        expect_same(*candidate, read);
        return;
      }
    ADD_FAILURE() << "unexpected status " << read.info.status;
  };

  constexpr int rounds = 12;
  std::barrier round_start(2);
  std::atomic<int> writers_done{ 0 };
  std::atomic<int> reads{ 0 };
  const auto write_rounds = [&](int w)
  {
    for (int round = 0; round < rounds; ++round)
    {
      round_start.arrive_and_wait(); // both write each round at once
      try
      {
        write_results(path, writers[w], true);
      }
      catch (const ResultsFileError& error) // caught here, so the other writer is not left waiting
      {
        ADD_FAILURE() << "writer " << w << ", round " << round << ": " << error.what();
      }
    }
    ++writers_done;
  };
  const auto read_while_they_write = [&]
  {
    while (writers_done < 2 || reads == 0)
    {
      expect_complete(read_results(path));
      ++reads;
    }
  };
  const int most_at_once = run_together(3,
                                        [&](int t)
                                        {
                                          if (t < 2)
                                            write_rounds(t);
                                          else
                                            read_while_they_write();
                                        });
  EXPECT_GE(most_at_once, 2) << "the threads never overlapped, so this test showed nothing";
  EXPECT_GT(reads, 0);
  const RunResult last = read_results(path);
  EXPECT_NE(last.info.status, before.info.status);
  expect_complete(last);
  EXPECT_TRUE(partial_files().empty());
}

std::vector<std::string> split(const std::string& line, char separator)
{
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, separator);)
    fields.push_back(field);
  return fields;
}

TEST_F(ResultsFileTest, CsvHasTheShearRowsInMillimetresAndKilopascals)
{
  const RunResult result = make_result();
  const fs::path path = file("curves.csv");
  write_curves_csv(path, result.curve, false);
  EXPECT_TRUE(partial_files().empty());

  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,"
            "vertical_displacement_mm,shear_strain,volumetric_strain,porosity,"
            "coordination_number,unbalanced_ratio,kinetic_energy_J,time_s,step,escaped_grains,stage");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);)
    rows.push_back(line);
  const auto shear_points = std::count_if(
    result.curve.begin(), result.curve.end(), [](const CurvePoint& p) { return p.stage == 3; });
  ASSERT_GT(shear_points, 0);
  ASSERT_EQ(static_cast<std::ptrdiff_t>(rows.size()), shear_points);

  const CurvePoint& first = *std::find_if(
    result.curve.begin(), result.curve.end(), [](const CurvePoint& p) { return p.stage == 3; });
  const std::vector<std::string> fields = split(rows.front(), ',');
  ASSERT_EQ(fields.size(), 14U);
  EXPECT_DOUBLE_EQ(std::stod(fields[0]), first.shear_displacement * 1e3);
  EXPECT_DOUBLE_EQ(std::stod(fields[1]), first.shear_stress / 1e3);
  EXPECT_DOUBLE_EQ(std::stod(fields[2]), 160.0);
  EXPECT_DOUBLE_EQ(std::stod(fields[3]), -0.02);
  EXPECT_DOUBLE_EQ(std::stod(fields[4]), first.shear_strain);
  EXPECT_DOUBLE_EQ(std::stod(fields[9]), first.kinetic_energy);
  EXPECT_DOUBLE_EQ(std::stod(fields[10]), first.time);
  EXPECT_EQ(fields[11], std::to_string(first.step));
  EXPECT_EQ(fields[12], std::to_string(first.escaped_grains));
  EXPECT_EQ(fields[13], "shear");
}

TEST_F(ResultsFileTest, CsvFollowsTheOverwriteRule)
{
  const fs::path path = file("curves.csv");
  write_bytes(path, "keep me\n");
  const std::string message =
    error_message([&] { write_curves_csv(path, make_result().curve, false); });
  EXPECT_NE(message.find("already exists"), std::string::npos) << message;
  EXPECT_EQ(read_bytes(path), "keep me\n");
  EXPECT_TRUE(partial_files().empty());
  write_curves_csv(path, make_result().curve, true);
  EXPECT_EQ(read_bytes(path).rfind("shear_displacement_mm,", 0), 0U);
}
} // namespace
TEST(ResultsFileFormat, VersionOneFilesReadWithIdsEqualToTheRows)
{
  // tests/data/demo_results.h5 was written in format version 1, before snapshots held ids.
  const RunResult r =
    read_results(fs::path(SHEARBOX_SOURCE_DIR) / "tests" / "data" / "demo_results.h5");
  ASSERT_FALSE(r.snapshots.empty());
  for (const Snapshot& s : r.snapshots)
  {
    ASSERT_EQ(s.id.size(), s.radius.size());
    for (std::size_t i = 0; i < s.id.size(); ++i)
      ASSERT_EQ(s.id[i], std::int64_t(i));
  }
}
} // namespace shearbox
