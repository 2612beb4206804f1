#include "gap/lab_dataset.hpp"

#include "io/lab_reference.hpp"
#include "io/toml_value.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;

const char* const column_u = "shear_displacement_mm";
const char* const column_tau = "shear_stress_kPa";
const char* const column_v = "vertical_displacement_mm";
const char* const column_sigma = "normal_stress_kPa";

/// What a lab can know of its own test: the apparatus, the grains, the state, the speed.
const std::set<std::string>& known_keys()
{
  static const std::set<std::string> keys{
    "box.length",           "box.width",           "box.height",       "box.gap",
    "specimen.diameter_min", "specimen.diameter_max", "specimen.scale", "specimen.porosity",
    "specimen.size_distribution", "material.density", "test.shear_velocity"};
  return keys;
}

/// .csv in any case (spreadsheets on some systems write .CSV).
bool is_csv(const fs::path& file)
{
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  return extension == ".csv";
}

struct Problems
{
  std::vector<std::string> list;
  void add(std::string text) { list.push_back(std::move(text)); }
};

void read_curve_file(const fs::path& file, const LabTable& table, LabDataset& lab, Problems& problems)
{
  std::vector<std::string> missing;
  for (const char* c : {column_u, column_tau, column_v, column_sigma})
    if (!table.column.count(c))
      missing.push_back(c);
  if (!missing.empty())
  {
    problems.add(fmt::format("{}: no column {} (a lab test has {}, {}, {} and {})", file.string(),
                             fmt::join(missing, ", "), column_u, column_tau, column_v, column_sigma));
    return;
  }
  if (table.rows.size() < 5)
  {
    problems.add(fmt::format("{}: {} data rows; a curve needs at least 5", file.string(), table.rows.size()));
    return;
  }
  const std::size_t iu = table.column.at(column_u), itau = table.column.at(column_tau),
                    iv = table.column.at(column_v), isigma = table.column.at(column_sigma);
  LabTest test;
  test.file = file;
  test.label = file.stem().string();
  double sigma_sum = 0.0, u_max = 0.0, v_max = 0.0, tau_max = 0.0;
  for (std::size_t r = 0; r < table.rows.size(); ++r)
  {
    const auto& row = table.rows[r];
    if (r > 0 && row[iu] < table.rows[r - 1][iu])
    {
      problems.add(fmt::format("{}:{}: the shear displacement goes back ({} mm after {} mm); it must not "
                               "decrease down the file", file.string(), table.line[r], row[iu],
                               table.rows[r - 1][iu]));
      return;
    }
    test.shear_displacement.push_back(1e-3 * row[iu]);
    test.shear_stress.push_back(1e3 * row[itau]);
    test.vertical_displacement.push_back(1e-3 * row[iv]);
    sigma_sum += row[isigma];
    u_max = std::max(u_max, std::abs(row[iu]));
    v_max = std::max(v_max, std::abs(row[iv]));
    tau_max = std::max(tau_max, std::abs(row[itau]));
  }
  const double sigma = sigma_sum / double(table.rows.size());
  bool units_ok = true;
  if (u_max < 0.1)
  {
    problems.add(fmt::format("{}: the shear displacement reaches only {} — this looks like metres; the "
                             "column is in millimetres", file.string(), u_max));
    units_ok = false;
  }
  if (v_max > 0.0 && v_max < 1e-3)
  {
    problems.add(fmt::format("{}: the vertical displacement stays within {} — this looks like metres; "
                             "the column is in millimetres", file.string(), v_max));
    units_ok = false;
  }
  if (sigma > 1e4 || tau_max > 1e4)
  {
    problems.add(fmt::format("{}: stresses up to {} — this looks like pascals; the columns are in "
                             "kilopascals", file.string(), std::max(sigma, tau_max)));
    units_ok = false;
  }
  else if (sigma < 1.0)
  {
    problems.add(fmt::format("{}: mean normal stress {} kPa — this looks like megapascals, or the "
                             "column is empty", file.string(), sigma));
    units_ok = false;
  }
  if (units_ok && u_max - std::abs(table.rows.front()[iu]) < 0.1)
    problems.add(fmt::format("{}: the shear displacement does not increase", file.string()));
  test.normal_stress = 1e3 * sigma;
  lab.tests.push_back(std::move(test));
}

void read_envelope_file(const fs::path& file, const LabTable& table, LabDataset& lab, Problems& problems)
{
  for (const char* c : {"normal_stress_kPa", "peak_shear_stress_kPa"})
    if (!table.column.count(c))
    {
      problems.add(fmt::format("{}: no column {} (an envelope file has normal_stress_kPa, "
                               "peak_shear_stress_kPa and optionally residual_shear_stress_kPa)",
                               file.string(), c));
      return;
    }
  const auto residual = table.column.find("residual_shear_stress_kPa");
  for (std::size_t r = 0; r < table.rows.size(); ++r)
  {
    const auto& row = table.rows[r];
    LabTest point;
    point.file = file;
    point.has_curve = false;
    point.normal_stress = 1e3 * row[table.column.at("normal_stress_kPa")];
    point.peak_shear_stress = 1e3 * row[table.column.at("peak_shear_stress_kPa")];
    if (residual != table.column.end() && std::isfinite(row[residual->second]))
      point.residual_shear_stress = 1e3 * row[residual->second];
    point.label = fmt::format("{} kPa", row[table.column.at("normal_stress_kPa")]);
    if (point.normal_stress > 1e7 || point.peak_shear_stress > 1e7)
      problems.add(fmt::format("{}:{}: stresses of {} — this looks like pascals; the columns are in "
                               "kilopascals", file.string(), table.line[r], point.normal_stress / 1e3));
    else if (point.normal_stress < 1e3)
      problems.add(fmt::format("{}:{}: normal stress {} kPa — this looks like megapascals", file.string(),
                               table.line[r], point.normal_stress / 1e3));
    lab.tests.push_back(std::move(point));
  }
}

void read_dataset_toml(const fs::path& file, LabDataset& lab, Problems& problems)
{
  toml::table root;
  try
  {
    root = toml::parse_file(file.string());
  }
  catch (const toml::parse_error& e)
  {
    problems.add(fmt::format("{}:{}: {}", file.string(), e.source().begin.line, e.description()));
    return;
  }
  lab.files_read.push_back(file);
  for (const auto& [section, node] : root)
  {
    const std::string name(section.str());
    const toml::table* table = node.as_table();
    if (!table)
    {
      problems.add(fmt::format("{}: '{}' must be a table ([box], [specimen], [material], [test] or "
                               "[uncertainty])", file.string(), name));
      continue;
    }
    for (const auto& [entry, value] : *table)
    {
      const std::string key = name + "." + std::string(entry.str());
      if (name == "uncertainty")
      {
        const auto number = value.value<double>();
        if (!number || !std::isfinite(*number) || *number < 0.0)
          problems.add(fmt::format("{}: {} must be a number >= 0", file.string(), key));
        else if (entry.str() == "shear_stress_kPa")
          lab.uncertainty.shear_stress = 1e3 * *number;
        else if (entry.str() == "vertical_displacement_mm")
          lab.uncertainty.vertical_displacement = 1e-3 * *number;
        else
          problems.add(fmt::format("{}: unknown key {} (uncertainty has shear_stress_kPa and "
                                   "vertical_displacement_mm)", file.string(), key));
        continue;
      }
      if (!known_keys().count(key))
      {
        problems.add(fmt::format("{}: '{}' is not something the diagnosis takes from the lab; it knows {}",
                                 file.string(), key, fmt::join(known_keys(), ", ")));
        continue;
      }
      try // the parameter's own limits, and its own type: 3 is 3.0
      {
        lab.known.emplace_back(key, checked_parameter(file.string(), value, key));
      }
      catch (const ConfigError& e) // "FILE:LINE: why"
      {
        problems.add(e.what());
      }
    }
  }
}
} // namespace

std::vector<std::vector<const LabTest*>> lab_stress_groups(const LabDataset& lab)
{
  std::vector<const LabTest*> sorted;
  for (const LabTest& t : lab.tests)
    sorted.push_back(&t);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const LabTest* a, const LabTest* b) { return a->normal_stress < b->normal_stress; });
  // Ascending, a test more than 2 % above the one before starts a new stress: the same groups
  // whatever order the files come in.
  std::vector<std::vector<const LabTest*>> groups;
  for (std::size_t i = 0; i < sorted.size(); ++i)
  {
    if (i == 0 || sorted[i]->normal_stress > (1.0 + lab_replicate_tolerance) * sorted[i - 1]->normal_stress)
      groups.emplace_back();
    groups.back().push_back(sorted[i]);
  }
  return groups;
}

double mean_normal_stress(const std::vector<const LabTest*>& group)
{
  double sum = 0.0;
  for (const LabTest* t : group)
    sum += t->normal_stress;
  return sum / double(group.size());
}

std::vector<double> lab_normal_stresses(const LabDataset& lab)
{
  std::vector<double> means;
  for (const auto& group : lab_stress_groups(lab))
    means.push_back(mean_normal_stress(group));
  return means;
}

LabDataset read_lab_dataset(const fs::path& source)
{
  LabDataset lab;
  lab.source = source;
  Problems problems;
  std::vector<fs::path> csv;
  std::error_code error;
  if (fs::is_directory(source, error))
  {
    for (const auto& entry : fs::directory_iterator(source))
      if (entry.is_regular_file() && is_csv(entry.path()))
        csv.push_back(entry.path());
    std::sort(csv.begin(), csv.end());
    if (csv.empty())
      throw ConfigError(fmt::format("lab folder '{}' holds no .csv file (one per test, with columns {}, {}, "
                                    "{}, {})", source.string(), column_u, column_tau, column_v, column_sigma));
    if (fs::exists(source / "dataset.toml"))
      read_dataset_toml(source / "dataset.toml", lab, problems);
  }
  else if (fs::is_regular_file(source, error))
    csv.push_back(source);
  else
    throw ConfigError(fmt::format("lab data '{}' does not exist (give a folder of test CSV files or an "
                                  "envelope CSV file)", source.string()));

  std::size_t curves = 0, envelopes = 0;
  for (const fs::path& file : csv)
  {
    LabTable table;
    try
    {
      table = read_lab_table(file, {"residual_shear_stress_kPa"}); // a point may lack its residual
    }
    catch (const ConfigError& e)
    {
      problems.add(e.what());
      continue;
    }
    lab.files_read.push_back(file);
    if (table.column.count("peak_shear_stress_kPa"))
    {
      ++envelopes;
      read_envelope_file(file, table, lab, problems);
    }
    else
    {
      ++curves;
      read_curve_file(file, table, lab, problems);
    }
  }
  if (curves && envelopes)
    problems.add(fmt::format("'{}' mixes test curves and envelope points; give one or the other",
                             source.string()));
  lab.envelope_only = envelopes > 0 && curves == 0;
  std::stable_sort(lab.tests.begin(), lab.tests.end(),
                   [](const LabTest& a, const LabTest& b) { return a.normal_stress < b.normal_stress; });
  if (problems.list.empty() && lab_normal_stresses(lab).size() < 2)
    problems.add(fmt::format("'{}' has tests at one normal stress only; a diagnosis needs at least two (it "
                             "fits at some and checks at the others)", source.string()));
  if (!problems.list.empty())
    throw ConfigError(fmt::format("the lab data cannot be used:\n  {}", fmt::join(problems.list, "\n  ")));
  return lab;
}
} // namespace shearbox
