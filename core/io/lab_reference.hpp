#pragma once
// Laboratory reference data to compare a simulation with: the peak-strength envelope of the
// reference study (resources/reference/lab_envelope.csv) and user-supplied lab curves (CSV with
// shear_displacement_mm, shear_stress_kPa and optionally vertical_displacement_mm columns).
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

namespace shearbox
{
/// Lab tests whose normal stresses differ by at most this fraction are replicates of one stress.
constexpr double lab_replicate_tolerance = 0.02;

struct LabPeak
{
  double normal_stress = 0.0;      ///< Pa
  double peak_shear_stress = 0.0;  ///< Pa
};

struct LabCurve
{
  std::string label;
  std::vector<double> shear_displacement;    ///< m
  std::vector<double> shear_stress;          ///< Pa
  std::vector<double> vertical_displacement; ///< m, empty when the file has no such column
};

/// A CSV table of numbers: the header's column names and the rows.
struct LabTable
{
  std::vector<std::string> header;            ///< the column names in the file's order
  std::map<std::string, std::size_t> column;  ///< name -> place in a row
  std::vector<std::vector<double>> rows;      ///< NaN where a cell is empty or its column not read
  std::vector<std::size_t> line;              ///< the file's line number of each row
};
/// Reads a CSV file with a header line ('#' lines, blank lines and rows of empty cells skipped).
/// Only the columns named in `numeric` are read, as finite numbers; any other column may hold
/// anything (a time, a note). A header name that differs from one of `numeric` only in case is
/// taken as it. A cell may be empty (NaN) only in a column named in `optional`. Throws ConfigError
/// naming the file, the line and the column for a value that is not a finite number, and the file
/// for one that is not comma-separated text (UTF-16, binary, semicolons or tabs, no header line).
LabTable read_lab_table(const std::filesystem::path& path, const std::set<std::string>& numeric,
                        const std::set<std::string>& optional = {});

/// Reads normal_stress_kPa,peak_shear_stress_kPa rows. Throws ConfigError naming the file and line.
std::vector<LabPeak> read_lab_envelope(const std::filesystem::path& path);
/// The envelope shipped with shearbox (resources/reference/lab_envelope.csv).
std::filesystem::path default_lab_envelope_path();
/// The lab peak measured at `normal_stress` (within 2 %), if the envelope has one: the mean of
/// its replicate points where it has several.
std::optional<LabPeak> lab_peak_at(const std::vector<LabPeak>& envelope, double normal_stress);

/// Reads a lab curve; the label is the file's stem. Throws ConfigError naming the file, the line
/// and the problem (missing column, not a number, NaN).
LabCurve read_lab_curve(const std::filesystem::path& path);
} // namespace shearbox
