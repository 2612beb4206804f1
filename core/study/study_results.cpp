#include "study/study_results.hpp"

#include "io/config.hpp"
#include "io/curves_csv.hpp"
#include "io/toml_value.hpp"
#include "util/error.hpp"
#include "util/parse_number.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace shearbox
{
namespace fs = std::filesystem;

ParameterValue CaseResult::value(const std::string& key) const
{
  for (const auto& [k, v] : varied)
    if (k == key)
      return v;
  return parameters.value(key);
}

std::vector<CaseResult> load_study_results(const fs::path& out)
{
  if (!fs::is_directory(out / "cases"))
    throw ResultsFileError(fmt::format("{} holds no study (no cases/ directory; make one with `shearbox study FILE --out {}`)",
                                       out.string(), out.string()));
  std::vector<CaseResult> cases;
  for (const auto& entry : fs::recursive_directory_iterator(out / "cases"))
  {
    if (entry.path().filename() != "case.toml")
      continue;
    CaseResult c;
    c.dir = entry.path().parent_path();
    try
    {
      const toml::table t = toml::parse_file(entry.path().string());
      c.index = static_cast<std::size_t>(t["index"].value_or(std::int64_t(0)));
      c.name = t["name"].value_or(std::string());
      c.study = t["study"].value_or(std::string());
      c.case_name = t["case"].value_or(std::string());
      c.figure = t["figure"].value_or(std::string());
      c.panel_by = t["panel_by"].value_or(std::string());
      c.series_by = t["series_by"].value_or(std::string());
      if (const toml::table* varied = t["varied"].as_table())
        for (const auto& [key, node] : *varied)
        {
          const std::string name(key.str());
          ParameterValue value = toml_to_value(node, name);
          try // in the parameter's own type: a seed written 1.0 is the integer 1
          {
            value = checked_parameter(c.dir.string(), node, name);
          }
          catch (const ConfigError&) // a key renamed since, a value beyond today's limits: as written
          {
          }
          c.varied.emplace_back(name, std::move(value));
        }
      // toml++ keeps keys sorted; the seed goes last, as in the case's name.
      std::stable_partition(c.varied.begin(), c.varied.end(), [](const auto& kv) { return kv.first != "specimen.seed"; });
    }
    catch (const std::exception& e) // a damaged case.toml: the case is named by its directory
    {
      c = CaseResult{};
      c.dir = entry.path().parent_path();
      c.index = std::numeric_limits<std::size_t>::max();
      c.name = fs::relative(c.dir, out / "cases").generic_string();
      c.problem = fmt::format("its case.toml cannot be read ({})", e.what());
    }
    std::string damage;
    c.record = read_case_record(c.dir / "status.toml", &damage);
    if (!damage.empty() && c.problem.empty())
      c.problem = "its status.toml is damaged: " + damage;
    try
    {
      c.parameters = load_config(c.dir / "config.toml");
    }
    catch (const ConfigError& e) // its numbers would be read against the defaults: not taken
    {
      if (c.record && c.problem.empty())
        c.problem = fmt::format("its config.toml cannot be read ({})", e.what());
    }
    if (c.complete() && fs::exists(c.dir / "curves.csv"))
    {
      try
      {
        c.curve = read_curves_csv(c.dir / "curves.csv");
        // A file cut short (a copy that stopped, a full disk) ends before the shear did.
        const double sheared = c.record->summary.final_shear_displacement;
        const double last = c.curve.empty() ? 0.0 : c.curve.back().shear_displacement;
        if (c.record->summary.has_shear && last < sheared - std::max(1e-5, 0.01 * sheared))
          c.problem = fmt::format("its curves.csv ends at {:.3f} mm of the {:.3f} mm it sheared (cut short?)", 1e3 * last,
                                  1e3 * sheared);
      }
      catch (const ResultsFileError& e)
      {
        c.problem = fmt::format("its curves.csv cannot be read ({})", e.what());
      }
    }
    cases.push_back(std::move(c));
  }
  if (cases.empty())
    throw ResultsFileError(fmt::format("{} holds no case of a study yet", out.string()));
  std::sort(cases.begin(), cases.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  return cases;
}

namespace
{
/// The first two fields of a study.csv row (the index and the name); a field may be quoted, as
/// the index quotes a name that holds a comma (a list value, "[0,0.002]").
std::optional<std::pair<std::string, std::string>> index_and_name(const std::string& line)
{
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (fields.size() < 2 && i <= line.size())
  {
    std::string field;
    if (i < line.size() && line[i] == '"')
    {
      for (++i; i < line.size(); ++i)
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"')
          field += line[++i];
        else if (line[i] == '"')
          break;
        else
          field += line[i];
      if (i >= line.size())
        return std::nullopt; // a quote never closed
      ++i;
    }
    else
      while (i < line.size() && line[i] != ',')
        field += line[i++];
    if (i < line.size() && line[i] != ',')
      return std::nullopt;
    fields.push_back(std::move(field));
    ++i;
  }
  if (fields.size() < 2)
    return std::nullopt;
  return std::pair(fields[0], fields[1]);
}
} // namespace

void keep_to_the_index(std::vector<CaseResult>& cases, const fs::path& out)
{
  std::ifstream in(out / "study.csv");
  std::string line;
  if (!std::getline(in, line) || line.rfind("index,name,", 0) != 0)
    return;
  std::map<std::string, std::size_t> place;
  while (std::getline(in, line))
  {
    const auto fields = index_and_name(line);
    const std::optional<double> k = fields ? parse_finite_number(fields->first) : std::nullopt;
    if (!k || *k < 0)
      return; // not an index this shearbox wrote: nothing is judged by it
    place[fields->second] = static_cast<std::size_t>(*k);
  }
  for (CaseResult& c : cases)
    if (const auto it = place.find(c.name); it != place.end())
      c.index = it->second;
    else // the first thing to know of it, whatever else is wrong
      c.problem = "it is not a case of the study as last run (study.csv): left over from an earlier study file";
  std::stable_sort(cases.begin(), cases.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
}
} // namespace shearbox
