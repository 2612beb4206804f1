#include "study/study_cases.hpp"

#include "io/config.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

namespace shearbox
{
namespace
{
/// The last part of a dotted key: "material.rolling_friction" -> "rolling_friction".
std::string short_key(const std::string& key)
{
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

void expand(const StudySpec& spec, std::vector<StudyCase>& out)
{
  if (!spec.parts.empty())
  {
    for (const StudySpec& part : spec.parts)
      expand(part, out);
    return;
  }
  std::vector<NamedCase> named = spec.cases;
  if (named.empty())
    named.push_back({});
  std::size_t combinations = 1;
  for (const auto& [key, values] : spec.grid)
    combinations *= values.size();
  const std::vector<std::int64_t> seeds = spec.seeds.empty() ? std::vector<std::int64_t>{-1} : spec.seeds;
  for (const NamedCase& n : named)
    for (std::size_t combination = 0; combination < combinations; ++combination)
      for (const std::int64_t seed : seeds)
      {
        StudyCase c;
        c.study = spec.name;
        c.base = spec.base;
        c.case_name = n.name;
        c.keep = spec.keep;
        c.figure = spec.figure;
        c.panel_by = spec.panel_by;
        c.series_by = spec.series_by;
        c.overrides = spec.fixed;
        c.overrides.insert(c.overrides.end(), n.overrides.begin(), n.overrides.end());
        // Mixed radix over the grid, the last key fastest.
        std::size_t rest = combination;
        Overrides grid_values(spec.grid.size());
        for (std::size_t g = spec.grid.size(); g-- > 0;)
        {
          const auto& [key, values] = spec.grid[g];
          grid_values[g] = {key, values[rest % values.size()]};
          rest /= values.size();
        }
        c.varied = grid_values;
        if (seed >= 0)
          c.varied.emplace_back("specimen.seed", seed);
        c.overrides.insert(c.overrides.end(), c.varied.begin(), c.varied.end());
        std::vector<std::string> parts;
        if (!n.name.empty())
          parts.push_back(n.name);
        for (const auto& [key, value] : c.varied)
          parts.push_back(fmt::format("{}={}", short_key(key), format_case_value(value)));
        std::string what = fmt::format("{}", fmt::join(parts, "_"));
        if (what.empty())
          what = "base";
        std::replace(what.begin(), what.end(), ' ', '-');
        std::replace(what.begin(), what.end(), '/', '-');
        c.name = spec.name + "/" + what;
        c.index = out.size();
        out.push_back(std::move(c));
      }
}
} // namespace

std::vector<StudyCase> expand_cases(const StudySpec& spec)
{
  std::vector<StudyCase> cases;
  expand(spec, cases);
  // A case's name is its directory: two of one name would overwrite each other's results.
  std::map<std::string, std::size_t> first;
  for (const StudyCase& c : cases)
  {
    if (const auto [it, fresh] = first.emplace(c.name, c.index); !fresh)
      throw ConfigError(fmt::format("{}: cases {} and {} (study '{}') are both named '{}' (a grid value listed twice, two values "
                                    "alike to six digits, or one study included twice): their results would share "
                                    "a directory", spec.file.string(), it->second, c.index, c.study, c.name));
    for (const auto& part : std::filesystem::path(c.name)) // a file system takes names of 255 bytes at most
      if (part.string().size() > 200)
        throw ConfigError(fmt::format("{}: case {} (study '{}') would be a directory named '{}...', {} characters; "
                                      "name its [[case]] or shorten the study's name (at most 200)",
                                      spec.file.string(), c.index, c.study, part.string().substr(0, 40),
                                      part.string().size()));
  }
  return cases;
}

Parameters case_parameters(const StudyCase& c)
{
  Parameters p = load_config(c.base);
  for (const auto& [key, value] : c.overrides)
    p.set(key, value);
  p.validate();
  return p;
}

ResolvedCase resolve_case(const StudyCase& c)
{
  try
  {
    return {case_parameters(c), {}};
  }
  catch (const std::exception& e)
  {
    return {std::nullopt, e.what()};
  }
}

std::string format_case_value(const ParameterValue& value)
{
  return std::visit(
    [](const auto& v) -> std::string
    {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, std::vector<double>>)
        return fmt::format("[{}]", fmt::join(v, ","));
      else if constexpr (std::is_same_v<T, bool>)
        return v ? "true" : "false";
      else if constexpr (std::is_same_v<T, double>)
        return fmt::format("{:g}", v);
      else
        return fmt::format("{}", v);
    },
    value);
}
} // namespace shearbox
