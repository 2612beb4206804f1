#include "gap/lab_dataset.hpp"

#include "io/lab_reference.hpp"
#include "io/toml_value.hpp"
#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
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
const char* const column_peak = "peak_shear_stress_kPa";
const char* const column_residual = "residual_shear_stress_kPa";

/// The line of the first row whose `column` is empty, or 0 when every row has it.
std::size_t first_empty_line(const LabTable& table, const char* column)
{
  const std::size_t k = table.column.at(column);
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    if (std::isnan(table.rows[r][k]))
      return table.line[r];
  return 0;
}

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
bool is_csv(const fs::path& file) { return lowercase(file.extension().string()) == ".csv"; }

struct Problems
{
  std::vector<std::string> list;
  void add(std::string text) { list.push_back(std::move(text)); }
};

/// Whether every row has each of `columns`; if not, the first empty cell is named.
bool all_filled(const fs::path& file, const LabTable& table, std::initializer_list<const char*> columns,
                Problems& problems)
{
  for (const char* c : columns)
    if (const std::size_t line = first_empty_line(table, c))
    {
      problems.add(fmt::format("{}:{}: no value in column {}", file.string(), line, c));
      return false;
    }
  return true;
}

std::string header_text(const LabTable& table) { return fmt::format("{}", fmt::join(table.header, ", ")); }

double median(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// The units and signs of one test's columns (mm, kPa, dilation positive), and that it is one
/// test at one normal stress: every problem found is added, and false returned if there is one.
bool check_curve(const fs::path& file, const LabTable& table, std::size_t iu, std::size_t itau, std::size_t iv,
                 double sigma, Problems& problems)
{
  const std::size_t before = problems.list.size();
  const double inf = std::numeric_limits<double>::infinity();
  double u_low = inf, u_high = -inf, v_low = inf, v_high = -inf, ratio_max = -inf, v_change = 0.0;
  const auto& first = table.rows.front();
  for (const auto& row : table.rows)
  {
    u_low = std::min(u_low, row[iu]);
    u_high = std::max(u_high, row[iu]);
    v_low = std::min(v_low, row[iv]);
    v_high = std::max(v_high, row[iv]);
    v_change = std::max(v_change, std::abs(row[iv] - first[iv])); // a gauge may start anywhere
    if (sigma > 0.0)
      ratio_max = std::max(ratio_max, row[itau] / sigma);
  }
  const double u_first = first[iu] + 0.0; // + 0.0: no "-0" in a message
  const double forward = u_high - u_first, backward = u_first - u_low; // mm from the first row
  if (sigma <= 0.0)
    problems.add(fmt::format("{}: the normal stress is {:.4g} kPa; compression is positive in normal_stress_kPa",
                             file.string(), sigma + 0.0));
  else if (sigma > 1e4) // a high-pressure box reaches a few MPa
    problems.add(fmt::format("{}: a normal stress of {:.4g} — this looks like pascals; the columns are in "
                             "kilopascals", file.string(), sigma));
  else if (sigma < 1.0)
    problems.add(fmt::format("{}: a normal stress of {:.4g} kPa — this looks like megapascals", file.string(), sigma));
  const bool u_in_mm = std::max(forward, backward) >= 0.1;
  if (!u_in_mm)
    problems.add(fmt::format("{}: the shear displacement moves only {:.4g} — this looks like metres; the column "
                             "is in millimetres", file.string(), std::max(forward, backward)));
  else if (forward < 0.9 && backward >= 0.9)
    problems.add(fmt::format("{}: the shear displacement runs from {:.4g} down to {:.4g} mm; it is counted "
                             "positive in the direction of shear (reverse its sign)", file.string(), u_first,
                             u_low + 0.0));
  else if (forward < 0.9)
    problems.add(fmt::format("{}: the test shears only {:.3g} mm; a direct shear test runs several millimetres, "
                             "past its peak (is the column in centimetres?)", file.string(), forward));
  if (v_change > 0.0 && v_change < 1e-3)
    problems.add(fmt::format("{}: the vertical displacement moves only {:.3g} — this looks like metres; the "
                             "column is in millimetres", file.string(), v_change));
  else if (u_in_mm && v_change > forward + 1.0)
    problems.add(fmt::format("{}: the vertical displacement moves {:.4g} mm over {:.4g} mm of shear, more than "
                             "a sand can dilate or settle — is the column in micrometres? it is in millimetres",
                             file.string(), v_change, forward));
  else if (v_high == v_low)
    problems.add(fmt::format("{}: vertical_displacement_mm is {:g} in every row: the cap's movement was not "
                             "measured, and the diagnosis compares it", file.string(), v_low + 0.0));
  const bool sigma_ok = sigma >= 1.0 && sigma <= 1e4;
  if (sigma_ok && ratio_max < 0.05)
    problems.add(fmt::format("{}: the shear stress never exceeds {:.2g} times the normal stress; a sand carries "
                             "0.4 to 1.2 at its peak — is shear_stress_kPa counted negative, in another unit "
                             "than normal_stress_kPa, or empty?", file.string(), std::max(ratio_max, 0.0) + 0.0));
  else if (sigma_ok && ratio_max > 5.0)
    problems.add(fmt::format("{}: the shear stress reaches {:.3g} times the normal stress, which no sand "
                             "carries — are shear_stress_kPa and normal_stress_kPa in the same unit (kPa)?",
                             file.string(), ratio_max));
  return problems.list.size() == before;
}

/// The rows of a test that shear, and a note where some at its end do not: rows after the
/// displacement reached its end (a logger that went on recording the unloading, or a hold) carry
/// no curve and would weigh on the residual. Two or more such rows are left out. A displacement
/// that hardly moves (a unit slip) or goes back after its end is left to the checks that name it.
std::pair<LabTable, std::string> shearing_rows(const fs::path& file, const LabTable& table, std::size_t iu,
                                               std::size_t itau)
{
  double u_start = std::numeric_limits<double>::infinity(), u_end = -u_start;
  for (const auto& row : table.rows)
    u_start = std::min(u_start, row[iu]), u_end = std::max(u_end, row[iu]);
  const double tolerance = 1e-4 * (u_end - u_start); // a logger's last digit
  std::size_t reached = 0; // the first row at the end displacement
  while (reached + 1 < table.rows.size() && table.rows[reached][iu] < u_end - tolerance)
    ++reached;
  const std::size_t after = table.rows.size() - reached - 1;
  const auto stays = [&](const std::vector<double>& row) { return row[iu] >= u_end - tolerance; };
  if (after < 2 || u_end - u_start < 0.1 ||
      !std::all_of(table.rows.begin() + std::ptrdiff_t(reached), table.rows.end(), stays))
    return {table, {}};
  std::string note = fmt::format("{}: the last {} rows (lines {} to {}) do not shear: the displacement stays at "
                                 "{:.4g} mm while the shear stress goes from {:.4g} to {:.4g} kPa (the test had "
                                 "stopped: a hold, or the unloading); they are not used",
                                 file.string(), after, table.line[reached + 1], table.line.back(), u_end,
                                 table.rows[reached][itau], table.rows.back()[itau]);
  LabTable kept = table;
  kept.rows.resize(reached + 1);
  kept.line.resize(reached + 1);
  return {std::move(kept), std::move(note)};
}

void read_curve_file(const fs::path& file, const LabTable& all_rows, LabDataset& lab, Problems& problems)
{
  std::vector<std::string> missing;
  for (const char* c : {column_u, column_tau, column_v, column_sigma})
    if (!all_rows.column.count(c))
      missing.push_back(c);
  if (!missing.empty())
  {
    problems.add(fmt::format("{}: no column {} (a lab test has {}, {}, {} and {}; an envelope file has "
                             "normal_stress_kPa and peak_shear_stress_kPa; this file's header: {})",
                             file.string(), fmt::join(missing, ", "), column_u, column_tau, column_v, column_sigma,
                             header_text(all_rows)));
    return;
  }
  if (all_rows.rows.size() < 5)
  {
    problems.add(fmt::format("{}: {} data rows; a curve needs at least 5", file.string(), all_rows.rows.size()));
    return;
  }
  if (!all_filled(file, all_rows, {column_u, column_tau, column_v, column_sigma}, problems))
    return;
  const std::size_t iu = all_rows.column.at(column_u), itau = all_rows.column.at(column_tau),
                    iv = all_rows.column.at(column_v), isigma = all_rows.column.at(column_sigma);
  const auto [table, cut_note] = shearing_rows(file, all_rows, iu, itau);
  if (table.rows.size() < 5)
  {
    problems.add(fmt::format("{}: {} of its rows shear; a curve needs at least 5", file.string(), table.rows.size()));
    return;
  }
  std::vector<double> sigmas;
  for (const auto& row : table.rows)
    sigmas.push_back(row[isigma]);
  // The median: a ramp to the load at the start, or the servo's wander, does not move it.
  const double sigma = median(sigmas);
  if (!check_curve(file, table, iu, itau, iv, sigma, problems))
    return;
  // Beyond the 0.9 mm that check_curve refuses, a test this short is more likely centimetres (a
  // 12 mm test reads 1.2) than a test stopped before its residual: said, not refused.
  if (const double run = table.rows.back()[iu] - table.rows.front()[iu]; run < 3.0)
    lab.notes.push_back(fmt::format("{}: the test shears only {:.3g} mm, short of most direct shear tests (5-12 mm): "
                                    "is shear_displacement_mm in centimetres?", file.string(), run));
  // One file is one test at one normal stress: two stresses in one file (a step in the sorted
  // values with a fifth of the rows or more on each side) are not averaged. A ramp to the load
  // at the start is less than a fifth; a load held over a shrinking area drifts without a step.
  std::vector<double> sorted = sigmas;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size(), fifth = (n + 4) / 5;
  for (std::size_t i = fifth; i + fifth <= n; ++i)
    if (sorted[i] - sorted[i - 1] > 0.1 * sigma)
    {
      problems.add(fmt::format("{}: the normal stress steps from {:.4g} to {:.4g} kPa within the file ({} rows "
                               "below, {} above); one file is one test at one normal stress",
                               file.string(), sorted[i - 1], sorted[i], i, n - i));
      return;
    }
  if (const double low = sorted[fifth - 1], high = sorted[n - fifth]; high - low > 0.1 * sigma)
    lab.notes.push_back(fmt::format("{}: the normal stress drifts from {:.4g} to {:.4g} kPa along the test (a "
                                    "constant load over a shrinking area?); the model holds {:.4g} kPa, its median, "
                                    "over B (L - d)", file.string(), low, high, sigma));
  LabTest test;
  test.file = file;
  test.label = file.stem().string();
  double v_high = -std::numeric_limits<double>::infinity();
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
    v_high = std::max(v_high, row[iv] - table.rows.front()[iv]);
  }
  const double v_end = table.rows.back()[iv] - table.rows.front()[iv];
  if (v_end < -0.05 && v_high < -0.1 * v_end) // down, and up by a tenth of that at most
    lab.notes.push_back(fmt::format("{}: the cap only goes down (to {:.3g} mm): a loose sand, or settlement "
                                    "counted positive? vertical_displacement_mm is positive for dilation",
                                    file.string(), v_end));
  test.normal_stress = 1e3 * sigma;
  lab.tests.push_back(std::move(test));
  if (!cut_note.empty())
    lab.notes.push_back(cut_note);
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
  if (table.rows.empty())
  {
    problems.add(fmt::format("{}: no data rows under its header", file.string()));
    return;
  }
  if (!all_filled(file, table, {column_sigma, column_peak}, problems))
    return;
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
    const std::string where = fmt::format("{}:{}", file.string(), table.line[r]);
    const double sigma = point.normal_stress / 1e3, peak = point.peak_shear_stress / 1e3;
    if (sigma <= 0.0)
      problems.add(fmt::format("{}: a normal stress of {:.4g} kPa; compression is positive", where, sigma));
    else if (sigma > 1e4) // as a test's (read_curve_file)
      problems.add(fmt::format("{}: stresses of {:.4g} — this looks like pascals; the columns are in kilopascals",
                               where, std::max(sigma, peak)));
    else if (sigma < 1.0)
      problems.add(fmt::format("{}: a normal stress of {:.4g} kPa — this looks like megapascals", where, sigma));
    else if (peak <= 0.05 * sigma || peak > 5.0 * sigma)
      problems.add(fmt::format("{}: a peak of {:.4g} kPa at {:.4g} kPa is {:.3g} times the normal stress; a sand "
                               "peaks at 0.4 to 1.2 times it", where, peak, sigma, peak / sigma));
    else if (point.residual_shear_stress > 1.02 * point.peak_shear_stress) // a peak read at a strain may sit a hair below
      problems.add(fmt::format("{}: the residual ({:.4g} kPa) is above the peak ({:.4g} kPa)", where,
                               point.residual_shear_stress / 1e3, peak));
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
        ParameterValue checked = checked_parameter(file.string(), value, key);
        const double* length = std::get_if<double>(&checked);
        // A box over a metre is refused here, tighter than the table's usual range (2 m); the
        // diameters' range (50 mm) is already tighter than any bound of this kind.
        if (length && key.rfind("box.", 0) == 0 && *length > 1.0)
          problems.add(fmt::format("{}: {} = {:g} m — this looks like millimetres; dataset.toml is in the "
                                   "configuration's units (metres)", file.string(), key, *length));
        else if (length && key == "test.shear_velocity" && *length > 0.2)
          problems.add(fmt::format("{}: test.shear_velocity = {:g} m/s is faster than any shear box and than the "
                                   "model can shear quasi-statically; it is in m/s (1 mm/min is 1.7e-5)",
                                   file.string(), *length));
        else if (const ParameterSpec* spec = find_parameter(key);
                 length && *length != 0.0 && key != "test.shear_velocity" && // a slow lab is no slip
                 (*length < spec->typical_min || *length > spec->typical_max))
        {
          // What `shearbox run` only warns of, the lab's own value, is refused: a unit slip here
          // would silently become the model's (a gap of 0.5 m, a density of 2.65 kg/m^3).
          const std::string slip = unit_slip_hint(*spec, *length);
          problems.add(fmt::format("{}: {} = {:g} {} is outside the usual range [{:g}, {:g}]: {}", file.string(), key,
                                   *length, spec->unit, spec->typical_min, spec->typical_max,
                                   slip.empty() ? std::string("is it in the configuration's units (SI)?") : slip));
        }
        else
          lab.known.emplace_back(key, std::move(checked));
      }
      catch (const ConfigError& e) // "FILE:LINE: why"
      {
        problems.add(e.what());
      }
    }
  }
  // The one rule between its keys a lab can break, named with the rest (the model's own check
  // would come only once everything else is right).
  const auto known = [&](const char* key) -> std::optional<double>
  {
    for (const auto& [k, v] : lab.known)
      if (k == key && std::holds_alternative<double>(v))
        return std::get<double>(v);
    return std::nullopt;
  };
  if (const auto d_min = known("specimen.diameter_min"), d_max = known("specimen.diameter_max");
      d_min && d_max && *d_min > *d_max)
    problems.add(fmt::format("{}: specimen.diameter_min = {:g} m is larger than specimen.diameter_max = {:g} m",
                             file.string(), *d_min, *d_max));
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
    {
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] == '.') // hidden: ._test.csv is macOS's, not a test
        continue;
      if (entry.is_regular_file() && is_csv(entry.path()))
        csv.push_back(entry.path());
      else if (name != "dataset.toml" && lowercase(name) == "dataset.toml" && !fs::exists(source / "dataset.toml"))
        problems.add(fmt::format("{}: not read; what the lab knows of its test is read from a file named "
                                 "exactly dataset.toml", entry.path().string()));
      else if (name != "dataset.toml" && lowercase(name).rfind("dataset", 0) == 0 && lowercase(name).find(".toml") != std::string::npos)
        lab.notes.push_back(fmt::format("{} is not read (only dataset.toml is)", entry.path().string()));
    }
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
      // Which cells must be filled depends on the kind of file, known from its header: checked below.
      const std::set<std::string> known{column_u, column_tau, column_v, column_sigma, column_peak, column_residual};
      table = read_lab_table(file, known, known);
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
  // A stated uncertainty as large as the stresses themselves makes every difference "no gap".
  double smallest_peak = std::numeric_limits<double>::infinity();
  for (const LabTest& t : lab.tests)
  {
    const double peak = t.has_curve ? *std::max_element(t.shear_stress.begin(), t.shear_stress.end())
                                    : t.peak_shear_stress;
    smallest_peak = std::min(smallest_peak, peak);
    // A stress ratio no sand gives is most often two columns in different units (MPa beside kPa):
    // said, not refused, since a cemented or a very loose material can still be diagnosed.
    const double ratio = peak / t.normal_stress;
    if (ratio > 1.8 || ratio < 0.1)
      lab.notes.push_back(fmt::format("{}: the peak shear stress is {:.3g} times the normal stress ({:.4g} against "
                                      "{:.4g} kPa), where a sand peaks at about 0.4 to 1.2 times it: are both columns in kPa?",
                                      t.file.string(), ratio, peak / 1e3, t.normal_stress / 1e3));
  }
  if (lab.uncertainty.shear_stress > 0.2 * smallest_peak)
    lab.notes.push_back(fmt::format("The stated uncertainty of a shear stress reading ({:.4g} kPa) is more "
                                    "than a fifth of the smallest peak ({:.4g} kPa): no difference in stress "
                                    "will count as a gap (is [uncertainty] shear_stress_kPa in kPa?)",
                                    lab.uncertainty.shear_stress / 1e3, smallest_peak / 1e3));
  return lab;
}
} // namespace shearbox
