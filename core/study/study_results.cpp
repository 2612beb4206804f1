#include "study/study_results.hpp"

#include "io/config.hpp"
#include "io/curves_csv.hpp"
#include "io/toml_value.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>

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
    catch (const std::exception&)
    {
      continue; // not a case this shearbox can read
    }
    c.record = read_case_record(c.dir / "status.toml");
    try
    {
      c.parameters = load_config(c.dir / "config.toml");
    }
    catch (const ConfigError& e) // its numbers would be read against the defaults: not taken
    {
      if (c.record)
        c.problem = fmt::format("its config.toml cannot be read ({})", e.what());
    }
    if (c.complete() && fs::exists(c.dir / "curves.csv"))
    {
      try
      {
        c.curve = read_curves_csv(c.dir / "curves.csv");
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
} // namespace shearbox
