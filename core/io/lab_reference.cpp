#include "io/lab_reference.hpp"

#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>

namespace shearbox
{
namespace
{
/// The fields of one CSV line, trimmed, as std::getline splits it (no field after a last comma).
/// A field in double quotes may hold commas and doubled quotes ("pause, reload"), as spreadsheets
/// write a note; what follows its closing quote is kept. A line break inside
/// quotes is not joined: a row ends with its line.
std::vector<std::string> split_csv(const std::string& line)
{
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\x1A'; };
  const auto trim = [&](std::string f)
  {
    std::size_t first = 0, last = f.size();
    while (first < last && blank(f[first]))
      ++first;
    while (last > first && blank(f[last - 1]))
      --last;
    return f.substr(first, last - first);
  };
  std::vector<std::string> fields;
  const std::size_t n = line.size();
  for (std::size_t k = 0; k < n; ++k) // one field and the comma after it
  {
    std::string field;
    bool opened = false; // quotes open a field only at its start (blanks aside), as in Python's csv
    for (bool quoted = false; k < n && (quoted || line[k] != ','); ++k)
      if (line[k] == '"' && quoted && k + 1 < n && line[k + 1] == '"')
        field += '"', ++k;
      else if (line[k] == '"' && quoted)
        quoted = false;
      else if (line[k] == '"' && !opened && trim(field).empty())
        field.clear(), quoted = opened = true;
      else
        field += line[k];
    fields.push_back(trim(std::move(field)));
  }
  return fields;
}

} // namespace

namespace
{
/// Why `line` is not a line of comma-separated text, or empty when it is.
std::string not_text(const std::string& line)
{
  if (line.find('\0') != std::string::npos)
    return "is not UTF-8 text (it holds NUL bytes, as a spreadsheet's \"Unicode text\" or UTF-16 does); save "
           "it as CSV (UTF-8)";
  for (unsigned char c : line)
    if (c < 0x20 && c != '\t' && c != '\r' && c != 0x1A) // 0x1A: the end-of-file mark of old DOS editors
      return "is not a text file";
  return {};
}
} // namespace

LabTable read_lab_table(const std::filesystem::path& path, const std::set<std::string>& numeric,
                        const std::set<std::string>& optional)
{
  if (std::filesystem::is_directory(path))
    throw ConfigError(fmt::format("lab data file '{}' is a folder, not a CSV file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ConfigError(fmt::format("cannot open lab data file '{}'", path.string()));
  LabTable table;
  std::vector<bool> read; // per column: one of `numeric`
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
      line.erase(0, 3); // a UTF-8 byte order mark, as spreadsheet programs write
    if (const std::string why = not_text(line); !why.empty())
      throw ConfigError(fmt::format("lab data file '{}' {}", path.string(), why));
    const auto first = line.find_first_not_of(" \t\r\x1A");
    if (first == std::string::npos || line[first] == '#')
      continue;
    const auto fields = split_csv(line);
    if (std::all_of(fields.begin(), fields.end(), [](const std::string& f) { return f.empty(); }))
      continue; // a row of empty cells, as spreadsheets leave
    if (table.header.empty())
    {
      if (fields.size() == 1 && line.find_first_of(";\t") != std::string::npos)
        throw ConfigError(fmt::format("{}:{}: the columns are separated by {}; shearbox reads comma-separated "
                                      "values with decimal points (save the sheet as CSV with commas)",
                                      path.string(), line_number, line.find(';') != std::string::npos ? "';'" : "tabs"));
      if (std::all_of(fields.begin(), fields.end(), [](const std::string& f) { return parse_finite_number(f).has_value(); }))
        throw ConfigError(fmt::format("{}:{}: the first line holds numbers, not column names: the header line "
                                      "is missing", path.string(), line_number));
      for (std::string name : fields)
      {
        for (const std::string& wanted : numeric) // Shear_Stress_kPa is shear_stress_kPa
          if (name != wanted && lowercase(name) == lowercase(wanted))
            name = wanted;
        const bool wanted = !name.empty() && numeric.count(name) > 0;
        const bool first_of_its_name = !name.empty() && table.column.emplace(name, table.header.size()).second;
        if (wanted && !first_of_its_name) // two of a column it reads; two "note" columns are no matter
          throw ConfigError(fmt::format("{}:{}: column '{}' appears twice in the header", path.string(),
                                        line_number, name));
        read.push_back(wanted);
        table.header.push_back(name);
      }
      continue;
    }
    std::size_t filled = fields.size(); // cells up to the last non-empty one
    while (filled > 0 && fields[filled - 1].empty())
      --filled;
    if (filled > table.header.size())
      throw ConfigError(fmt::format("{}:{}: {} values, the header has {} columns (a comma inside a value, as in a "
                                    "note? put that value in double quotes)", path.string(), line_number,
                                    filled, table.header.size()));
    std::vector<double> row(table.header.size(), std::nan(""));
    for (std::size_t k = 0; k < table.header.size(); ++k)
    {
      if (!read[k])
        continue;
      const std::string cell = k < fields.size() ? fields[k] : std::string();
      if (cell.empty())
      {
        if (!optional.count(table.header[k]))
          throw ConfigError(fmt::format("{}:{}: no value in column {}", path.string(), line_number, table.header[k]));
        continue;
      }
      const auto value = parse_finite_number(cell);
      if (!value)
      {
        // A units row under the header ("mm, kPa, ...") is what a spreadsheet export often adds.
        const std::string lower = lowercase(cell);
        const bool words = std::any_of(lower.begin(), lower.end(), [](unsigned char c) { return std::isalpha(c); }) &&
                           lower.find("nan") == std::string::npos && lower.find("inf") == std::string::npos;
        throw ConfigError(fmt::format("{}:{}: column {}: '{}' is not a finite number{}", path.string(), line_number,
                                      table.header[k], cell,
                                      table.rows.empty() && words
                                        ? " (a row of units under the header? the units are in the column names; "
                                          "remove that row)"
                                        : ""));
      }
      row[k] = *value;
    }
    table.rows.push_back(std::move(row));
    table.line.push_back(line_number);
  }
  if (table.header.empty())
    throw ConfigError(fmt::format("lab data file '{}' is empty", path.string()));
  return table;
}

namespace
{
std::size_t require_column(const LabTable& table, const std::string& name,
                           const std::filesystem::path& path)
{
  const auto found = table.column.find(name);
  if (found == table.column.end())
    throw ConfigError(fmt::format("lab data file '{}' has no column '{}'", path.string(), name));
  return found->second;
}
} // namespace

std::vector<LabPeak> read_lab_envelope(const std::filesystem::path& path)
{
  const LabTable table = read_lab_table(path, {"normal_stress_kPa", "peak_shear_stress_kPa"});
  const auto sigma = require_column(table, "normal_stress_kPa", path);
  const auto tau = require_column(table, "peak_shear_stress_kPa", path);
  std::vector<LabPeak> envelope;
  for (std::size_t r = 0; r < table.rows.size(); ++r)
  {
    const double s = table.rows[r][sigma], t = table.rows[r][tau];
    if (s <= 0.0 || t <= 0.0)
      throw ConfigError(fmt::format("{}:{}: a peak of {:g} kPa at a normal stress of {:g} kPa; both are positive, in kPa",
                                    path.string(), table.line[r], t, s));
    envelope.push_back({1e3 * s, 1e3 * t});
  }
  if (envelope.empty())
    throw ConfigError(fmt::format("lab data file '{}' has no data rows", path.string()));
  return envelope;
}

std::filesystem::path default_lab_envelope_path()
{
  return std::filesystem::path(SHEARBOX_RESOURCE_DIR) / "reference" / "lab_envelope.csv";
}

std::optional<LabPeak> lab_peak_at(const std::vector<LabPeak>& envelope, double normal_stress)
{
  LabPeak sum;
  std::size_t n = 0;
  for (const auto& peak : envelope)
    if (std::abs(peak.normal_stress - normal_stress) <= lab_replicate_tolerance * std::abs(peak.normal_stress))
    {
      sum.normal_stress += peak.normal_stress;
      sum.peak_shear_stress += peak.peak_shear_stress;
      ++n;
    }
  if (n == 0)
    return std::nullopt;
  return LabPeak{sum.normal_stress / double(n), sum.peak_shear_stress / double(n)};
}

LabCurve read_lab_curve(const std::filesystem::path& path)
{
  const LabTable table = read_lab_table(path, {"shear_displacement_mm", "shear_stress_kPa", "vertical_displacement_mm"});
  const auto x = require_column(table, "shear_displacement_mm", path);
  const auto tau = require_column(table, "shear_stress_kPa", path);
  const auto dz = table.column.find("vertical_displacement_mm");
  LabCurve curve;
  curve.label = path.stem().string();
  for (const auto& row : table.rows)
  {
    curve.shear_displacement.push_back(1e-3 * row[x]);
    curve.shear_stress.push_back(1e3 * row[tau]);
    if (dz != table.column.end())
      curve.vertical_displacement.push_back(1e-3 * row[dz->second]);
  }
  if (curve.shear_displacement.empty())
    throw ConfigError(fmt::format("lab data file '{}' has no data rows", path.string()));
  return curve;
}
} // namespace shearbox
