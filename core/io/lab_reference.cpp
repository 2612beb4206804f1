#include "io/lab_reference.hpp"

#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace shearbox
{
namespace
{
std::vector<std::string> split_csv(const std::string& line)
{
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ','))
  {
    const auto first = field.find_first_not_of(" \t\r\"");
    const auto last = field.find_last_not_of(" \t\r\"");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  return fields;
}

} // namespace

LabTable read_lab_table(const std::filesystem::path& path, const std::set<std::string>& optional)
{
  std::ifstream in(path);
  if (!in)
    throw ConfigError(fmt::format("cannot open lab data file '{}'", path.string()));
  LabTable table;
  std::vector<std::string> names; // the header's columns in order
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line))
  {
    ++line_number;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
      line.erase(0, 3); // a UTF-8 byte order mark, as spreadsheet programs write
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#')
      continue;
    const auto fields = split_csv(line);
    if (table.column.empty())
    {
      for (std::size_t k = 0; k < fields.size(); ++k)
        if (!table.column.emplace(fields[k], k).second)
          throw ConfigError(fmt::format("{}:{}: column '{}' appears twice in the header",
                                        path.string(), line_number, fields[k]));
      names = fields;
      continue;
    }
    std::vector<double> row;
    for (std::size_t k = 0; k < fields.size(); ++k)
    {
      if (fields[k].empty() && k < names.size() && optional.count(names[k]))
      {
        row.push_back(std::nan(""));
        continue;
      }
      const auto value = parse_finite_number(fields[k]);
      if (!value)
        throw ConfigError(fmt::format("{}:{}: '{}' is not a finite number", path.string(),
                                      line_number, fields[k]));
      row.push_back(*value);
    }
    while (row.size() < names.size() && optional.count(names[row.size()])) // left off at the end
      row.push_back(std::nan(""));
    if (row.size() != table.column.size())
      throw ConfigError(fmt::format("{}:{}: {} values, the header has {} columns", path.string(),
                                    line_number, row.size(), table.column.size()));
    table.rows.push_back(std::move(row));
    table.line.push_back(line_number);
  }
  if (table.column.empty())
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
  const LabTable table = read_lab_table(path);
  const auto sigma = require_column(table, "normal_stress_kPa", path);
  const auto tau = require_column(table, "peak_shear_stress_kPa", path);
  std::vector<LabPeak> envelope;
  for (const auto& row : table.rows)
    envelope.push_back({1e3 * row[sigma], 1e3 * row[tau]});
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
  const LabTable table = read_lab_table(path);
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
