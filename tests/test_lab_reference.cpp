// Lab reference data: the shipped peak envelope and user lab curves, with clear errors naming the
// file, the line and the problem.
#include "io/lab_reference.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <clocale>
#include <fstream>

#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using namespace shearbox;

fs::path write_temp(const std::string& name, const std::string& text)
{
  // One folder per process: two test runs at once must not share files.
  const fs::path dir = fs::temp_directory_path() / ("shearbox_lab_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const fs::path& path)
{
  try
  {
    read_lab_curve(path);
  }
  catch (const ConfigError& e)
  {
    return e.what();
  }
  return "no error";
}

TEST(LabReference, ShippedEnvelopeHoldsThePaperPeaks)
{
  const auto envelope = read_lab_envelope(default_lab_envelope_path());
  ASSERT_EQ(envelope.size(), 3u);
  const auto peak = lab_peak_at(envelope, 160e3);
  ASSERT_TRUE(peak.has_value());
  EXPECT_DOUBLE_EQ(peak->peak_shear_stress, 120e3);
  EXPECT_DOUBLE_EQ(lab_peak_at(envelope, 40.5e3)->peak_shear_stress, 36e3); // within 2 %
  EXPECT_FALSE(lab_peak_at(envelope, 100e3).has_value());
}

TEST(LabReference, ReplicatePeaksAtOneStressAreTheirMean)
{
  const std::vector<LabPeak> envelope{{40e3, 36e3}, {80e3, 60e3}, {80.5e3, 66e3}, {160e3, 120e3}};
  const auto peak = lab_peak_at(envelope, 80e3);
  ASSERT_TRUE(peak.has_value());
  EXPECT_DOUBLE_EQ(peak->peak_shear_stress, 63e3) << "not the first replicate's 60 kPa";
  EXPECT_DOUBLE_EQ(peak->normal_stress, 80.25e3);
}

TEST(LabReference, CurveInMillimetresAndKilopascals)
{
  const auto path = write_temp("shearbox_lab_a.csv", "# a comment\n"
                                                     "shear_displacement_mm, shear_stress_kPa, vertical_displacement_mm\n"
                                                     "0, 0, 0\n1.5, 80.5, -0.02\n3, 110, 0.1\n");
  const LabCurve c = read_lab_curve(path);
  EXPECT_EQ(c.label, "shearbox_lab_a");
  ASSERT_EQ(c.shear_displacement.size(), 3u);
  EXPECT_DOUBLE_EQ(c.shear_displacement[1], 1.5e-3);
  EXPECT_DOUBLE_EQ(c.shear_stress[1], 80.5e3);
  ASSERT_EQ(c.vertical_displacement.size(), 3u);
  EXPECT_DOUBLE_EQ(c.vertical_displacement[1], -0.02e-3);
  // Without the optional column.
  const auto short_path = write_temp("shearbox_lab_b.csv", "shear_stress_kPa,shear_displacement_mm\n10,1\n");
  const LabCurve s = read_lab_curve(short_path);
  EXPECT_TRUE(s.vertical_displacement.empty());
  EXPECT_DOUBLE_EQ(s.shear_displacement[0], 1e-3);
}

TEST(LabReference, SpreadsheetExportsAreRead)
{
  // A byte order mark, quoted header names and an indented comment, as spreadsheets write them.
  const auto path = write_temp("shearbox_lab_g.csv", "\xEF\xBB\xBF\"shear_displacement_mm\",\"shear_stress_kPa\"\n"
                                                     "  # measured 2023\n0.5,40\n");
  const LabCurve c = read_lab_curve(path);
  ASSERT_EQ(c.shear_stress.size(), 1u);
  EXPECT_DOUBLE_EQ(c.shear_stress[0], 40e3);
  const auto twice = write_temp("shearbox_lab_h.csv", "shear_displacement_mm,shear_displacement_mm,shear_stress_kPa\n1,2,3\n");
  EXPECT_NE(error_of(twice).find("column 'shear_displacement_mm' appears twice"), std::string::npos) << error_of(twice);
}

TEST(LabReference, ColumnsItDoesNotReadMayHoldAnythingAndNamesDifferOnlyInCase)
{
  // A time and a note beside the curve, empty cells in them, Excel's trailing ",,," rows.
  const auto path = write_temp("shearbox_lab_k.csv", ",,,\r\ntime_s,Shear_Displacement_mm,SHEAR_STRESS_KPA,note,note\r\n"
                                                     "0,0,0,start\r\n,1,40,\r\n2,2,45,peak?,!\r\n,,,\r\n\x1A");
  const LabCurve c = read_lab_curve(path);
  ASSERT_EQ(c.shear_stress.size(), 3u);
  EXPECT_DOUBLE_EQ(c.shear_stress[2], 45e3);
  EXPECT_DOUBLE_EQ(c.shear_displacement[1], 1e-3);
}

TEST(LabReference, AFileThatIsNotCommaSeparatedTextSaysWhatItIs)
{
  const std::string utf16("\xFF\xFEs\0h\0e\0a\0r\0,\0", 12);
  EXPECT_NE(error_of(write_temp("shearbox_lab_l.csv", utf16)).find("save it as CSV (UTF-8)"), std::string::npos);
  const std::string semicolons = error_of(write_temp("shearbox_lab_m.csv", "shear_displacement_mm;shear_stress_kPa\n0,5;40\n"));
  EXPECT_NE(semicolons.find(":1: the columns are separated by ';'"), std::string::npos) << semicolons;
  const std::string tabs = error_of(write_temp("shearbox_lab_n.csv", "shear_displacement_mm\tshear_stress_kPa\n0.5\t40\n"));
  EXPECT_NE(tabs.find("separated by tabs"), std::string::npos) << tabs;
  const std::string numbers = error_of(write_temp("shearbox_lab_o.csv", "0,0\n1,40\n"));
  EXPECT_NE(numbers.find(":1: the first line holds numbers, not column names"), std::string::npos) << numbers;
  const std::string binary = error_of(write_temp("shearbox_lab_p.csv", std::string("PK\x03\x04\x14", 5)));
  EXPECT_NE(binary.find("is not a text file"), std::string::npos) << binary;
}

TEST(LabReference, NumbersIgnoreTheLocale)
{
  // A GUI may switch LC_NUMERIC to a decimal-comma locale; files keep decimal points.
  const char* before = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = before ? before : "C";
  if (!std::setlocale(LC_NUMERIC, "de_DE.UTF-8"))
    GTEST_SKIP() << "the de_DE.UTF-8 locale is not installed here";
  const auto path = write_temp("shearbox_lab_i.csv", "shear_displacement_mm,shear_stress_kPa\n1.5,80.25\n");
  const LabCurve c = read_lab_curve(path);
  std::setlocale(LC_NUMERIC, saved.c_str());
  EXPECT_DOUBLE_EQ(c.shear_stress[0], 80.25e3);
}

TEST(LabReference, BadFilesAreExplained)
{
  EXPECT_NE(error_of("/nonexistent/lab.csv").find("cannot open lab data file '/nonexistent/lab.csv'"),
            std::string::npos);
  const auto missing = write_temp("shearbox_lab_c.csv", "displacement,stress\n1,2\n");
  EXPECT_NE(error_of(missing).find("has no column 'shear_displacement_mm'"), std::string::npos)
    << error_of(missing);
  const auto nan = write_temp("shearbox_lab_d.csv", "shear_displacement_mm,shear_stress_kPa\n1,nan\n");
  EXPECT_NE(error_of(nan).find(":2: column shear_stress_kPa: 'nan' is not a finite number"), std::string::npos)
    << error_of(nan);
  const auto ragged = write_temp("shearbox_lab_e.csv", "shear_displacement_mm,shear_stress_kPa\n1\n");
  EXPECT_NE(error_of(ragged).find(":2: no value in column shear_stress_kPa"), std::string::npos) << error_of(ragged);
  const auto longer = write_temp("shearbox_lab_j.csv", "shear_displacement_mm,shear_stress_kPa\n1,2,3\n");
  EXPECT_NE(error_of(longer).find(":2: 3 values, the header has 2 columns"), std::string::npos) << error_of(longer);
  const auto empty = write_temp("shearbox_lab_f.csv", "shear_displacement_mm,shear_stress_kPa\n");
  EXPECT_NE(error_of(empty).find("has no data rows"), std::string::npos) << error_of(empty);
  EXPECT_NE(error_of(empty.parent_path()).find("is a folder, not a CSV file"), std::string::npos);
}

TEST(LabReference, AnEnvelopeWithoutPeaksOrWithNegativeOnesIsRefused)
{
  const auto envelope_error = [](const fs::path& path) {
    try
    {
      (void)read_lab_envelope(path);
    }
    catch (const ConfigError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto header = write_temp("shearbox_env_a.csv", "normal_stress_kPa,peak_shear_stress_kPa\n");
  EXPECT_NE(envelope_error(header).find("has no data rows"), std::string::npos) << envelope_error(header);
  const auto negative = write_temp("shearbox_env_b.csv", "normal_stress_kPa,peak_shear_stress_kPa\n40,36\n-40,30\n");
  EXPECT_NE(envelope_error(negative).find(":3: a peak of 30 kPa at a normal stress of -40 kPa"), std::string::npos)
    << envelope_error(negative);
}
} // namespace
