#include "gap/gap_candidates.hpp"

#include "io/toml_value.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>

namespace shearbox
{
namespace
{
[[noreturn]] void fail(const std::filesystem::path& file, const toml::node& at, const std::string& what)
{
  throw ConfigError(fmt::format("{}:{}: {}", file.string(), at.source().begin.line, what));
}

double number(const std::filesystem::path& file, const toml::table& t, const char* key)
{
  const toml::node* node = t.get(key);
  if (!node)
    fail(file, t, fmt::format("missing '{}'", key));
  const auto v = node->value<double>();
  if (!v)
    fail(file, *node, fmt::format("'{}' must be a number", key));
  return *v;
}

CandidateParameter read_parameter(const std::filesystem::path& file, const toml::table& t)
{
  CandidateParameter p;
  const auto key = t["key"].value<std::string>();
  if (!key)
    fail(file, t, "a parameter needs key = \"section.name\"");
  p.key = *key;
  Parameters scratch;
  try
  {
    (void)scratch.real(p.key);
  }
  catch (const std::exception&)
  {
    fail(file, t, fmt::format("'{}' is not a numeric parameter of shearbox (shearbox params)", p.key));
  }
  const toml::node* off = t.get("off");
  if (!off)
    fail(file, t, "missing 'off' (a number, \"model\" or \"initial_porosity\")");
  if (const auto text = off->value<std::string>())
  {
    if (*text == "model")
      p.off = OffValue::Model;
    else if (*text == "initial_porosity")
      p.off = OffValue::InitialPorosity;
    else
      fail(file, *off, fmt::format("off = \"{}\": give a number, \"model\" or \"initial_porosity\"", *text));
  }
  else
    p.off_value = number(file, t, "off");
  p.lower = number(file, t, "lower");
  p.upper = number(file, t, "upper");
  const toml::array* probes = t["probes"].as_array();
  if (!probes || probes->size() != 2)
    fail(file, t, "probes must be a list of two values");
  for (const auto& v : *probes)
  {
    const auto x = v.value<double>();
    if (!x || *x < p.lower || *x > p.upper)
      fail(file, v, fmt::format("a probe of {} must be a number within [{}, {}]", p.key, p.lower, p.upper));
    p.probes.push_back(*x);
    try
    {
      scratch.set(p.key, *x);
    }
    catch (const ConfigError& e)
    {
      fail(file, v, e.what());
    }
  }
  if (p.probes[0] == p.probes[1] || !(p.lower < p.upper))
    fail(file, t, "the two probes must differ and lower < upper");
  // The fit may land anywhere in [lower, upper] and its value is run again.
  for (const double bound : {p.lower, p.upper})
    try
    {
      scratch.set(p.key, bound);
    }
    catch (const ConfigError& e)
    {
      fail(file, t, fmt::format("the range [{}, {}] of {} must lie within the parameter's: {}",
                                p.lower, p.upper, p.key, e.what()));
    }
  return p;
}
} // namespace

const std::vector<std::string>& candidate_identifiers()
{
  static const std::vector<std::string> ids{"recalibration", "wall_friction", "cohesion", "shape",
                                            "density",       "box_gap",       "rolling_damping"};
  return ids;
}

std::filesystem::path default_candidates_path()
{
  return std::filesystem::path(SHEARBOX_RESOURCE_DIR) / "gap" / "candidates.toml";
}

std::vector<Candidate> load_candidates(const std::filesystem::path& file)
{
  toml::table root;
  try
  {
    root = toml::parse_file(file.string());
  }
  catch (const toml::parse_error& e)
  {
    throw ConfigError(fmt::format("{}:{}: {}", file.string(), e.source().begin.line, e.description()));
  }
  const toml::array* list = root["candidate"].as_array();
  if (!list || list->empty())
    throw ConfigError(fmt::format("{}: no [[candidate]]", file.string()));
  std::vector<Candidate> candidates;
  for (const auto& node : *list)
  {
    const toml::table* t = node.as_table();
    if (!t)
      fail(file, node, "[[candidate]] must be a table");
    Candidate c;
    c.name = (*t)["name"].value_or(std::string());
    const auto& ids = candidate_identifiers();
    if (std::find(ids.begin(), ids.end(), c.name) == ids.end())
      fail(file, *t, fmt::format("candidate name '{}' is none of {}", c.name, fmt::join(ids, ", ")));
    if (std::any_of(candidates.begin(), candidates.end(), [&](const Candidate& o) { return o.name == c.name; }))
      fail(file, *t, fmt::format("candidate '{}' appears twice", c.name));
    c.description = (*t)["description"].value_or(std::string());
    if (const toml::table* set = (*t)["set"].as_table())
      flatten_parameters(file.string(), *set, "", c.set);
    const toml::array* parameters = (*t)["parameter"].as_array();
    if (!parameters || parameters->empty())
      fail(file, *t, fmt::format("candidate '{}' has no [[candidate.parameter]]", c.name));
    for (const auto& p : *parameters)
    {
      if (!p.as_table())
        fail(file, p, "[[candidate.parameter]] must be a table");
      c.parameters.push_back(read_parameter(file, *p.as_table()));
    }
    for (const auto& [key, value] : *t)
      if (key.str() != "name" && key.str() != "description" && key.str() != "set" && key.str() != "parameter")
        fail(file, value, fmt::format("unknown key '{}' in [[candidate]]", key.str()));
    candidates.push_back(std::move(c));
  }
  if (std::none_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.name == "recalibration"; }))
    throw ConfigError(fmt::format("{}: the null candidate 'recalibration' is missing; the diagnosis weighs every "
                                  "effect against a re-fit of the model's own parameters", file.string()));
  return candidates;
}
} // namespace shearbox
