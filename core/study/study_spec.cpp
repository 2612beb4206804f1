#include "study/study_spec.hpp"

#include "io/parameters.hpp"
#include "io/toml_value.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <set>

namespace shearbox
{
namespace
{
namespace fs = std::filesystem;

struct Reader
{
  std::string origin; // the file, for messages

  [[noreturn]] void fail(const toml::node& at, const std::string& what) const
  {
    throw ConfigError(fmt::format("{}:{}: {}", origin, at.source().begin.line, what));
  }

  /// Parameter values of a table, nested tables flattened into dotted keys, each one checked.
  void overrides(const toml::table& table, const std::string& prefix, Overrides& out,
                 const std::set<std::string>& skip = {}) const
  {
    flatten_parameters(origin, table, prefix, out, skip);
    std::set<std::string> seen;
    for (const auto& [key, value] : out) // "material.friction" = 0.5 and material.friction = 0.6
      if (!seen.insert(key).second)
        fail(table, fmt::format("{} is given twice (once as a quoted \"{}\" and once as a dotted key or table)", key, key));
  }

  ParameterValue checked(const toml::node& node, const std::string& key) const
  {
    return checked_parameter(origin, node, key);
  }

  struct GridList
  {
    std::string key;
    std::vector<ParameterValue> values;
    toml::source_position at; ///< where the file writes it
  };

  void grid(const toml::table& table, const std::string& prefix, std::vector<GridList>& out) const
  {
    for (const auto& [name, node] : table)
    {
      const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
      if (const toml::table* sub = node.as_table())
      {
        grid(*sub, key, out);
        continue;
      }
      const toml::array* values = node.as_array();
      if (values == nullptr || values->empty())
        fail(node, fmt::format("grid {} must be a non-empty list of the values to run, e.g. {} = [0.1, 0.3]", key, key));
      std::vector<ParameterValue> list;
      for (const toml::node& v : *values)
        list.push_back(checked(v, key));
      out.push_back({key, std::move(list), node.source().begin});
    }
  }

  /// The grid's keys in the order the file writes them (toml++ keeps a table's keys sorted): the
  /// first varies slowest.
  std::vector<std::pair<std::string, std::vector<ParameterValue>>> grid_in_file_order(const toml::table& table) const
  {
    std::vector<GridList> lists;
    grid(table, "", lists);
    std::set<std::string> seen;
    for (const GridList& l : lists)
      if (!seen.insert(l.key).second)
        fail(table, fmt::format("the grid gives {} twice (once as a quoted \"{}\" and once as a dotted key or table)",
                                l.key, l.key));
    std::stable_sort(lists.begin(), lists.end(), [](const GridList& a, const GridList& b)
                     { return std::pair(a.at.line, a.at.column) < std::pair(b.at.line, b.at.column); });
    std::vector<std::pair<std::string, std::vector<ParameterValue>>> out;
    for (GridList& l : lists)
      out.emplace_back(std::move(l.key), std::move(l.values));
    return out;
  }

  std::string text(const toml::table& table, const std::string& key) const
  {
    const toml::node* node = table.get(key);
    if (node == nullptr)
      return {};
    if (!node->is_string())
      fail(*node, fmt::format("study.{} must be a text in quotes", key));
    return node->as_string()->get();
  }
};

bool plain_name(const std::string& name)
{
  return !name.empty() && name != "." && name != ".." &&
         std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '+' || c == '='; });
}

StudySpec load(const fs::path& file, std::vector<fs::path>& including)
{
  const fs::path absolute = fs::absolute(file).lexically_normal();
  if (std::find(including.begin(), including.end(), absolute) != including.end())
    throw ConfigError(fmt::format("{}: the study includes itself (through {})", file.string(), including.back().string()));
  if (!fs::exists(absolute))
    throw ConfigError(fmt::format("cannot open study file '{}': no such file", file.string()));
  toml::table root;
  try
  {
    root = toml::parse_file(absolute.string());
  }
  catch (const toml::parse_error& e)
  {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", file.string(), e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  const Reader r{file.string()};
  for (const auto& [name, node] : root)
    if (name != "study" && name != "set" && name != "grid" && name != "case")
      r.fail(node, fmt::format("unknown table [{}] (a study has [study], [set], [grid] and [[case]])", name.str()));
  const toml::table* study = root["study"].as_table();
  if (study == nullptr)
    throw ConfigError(fmt::format("{}: no [study] table (a study file needs at least [study] with base = \"CONFIG.toml\")", file.string()));

  StudySpec spec;
  spec.file = absolute;
  const std::set<std::string> known{"name", "description", "base", "seeds", "replicates", "keep",
                                    "include", "figure", "panel_by", "series_by"};
  for (const auto& [name, node] : *study)
    if (known.count(std::string(name.str())) == 0)
      r.fail(node, fmt::format("unknown key study.{} (known: name, description, base, seeds, replicates, keep, include, figure, panel_by, series_by)", name.str()));
  spec.name = r.text(*study, "name");
  if (spec.name.empty())
    spec.name = file.stem().string();
  if (!plain_name(spec.name))
    r.fail(*study, fmt::format("study.name '{}' must be a plain name (letters, digits, _ - . + =): it names the cases' directory", spec.name));
  spec.description = r.text(*study, "description");
  spec.figure = r.text(*study, "figure");
  spec.panel_by = r.text(*study, "panel_by");
  spec.series_by = r.text(*study, "series_by");
  for (const char* by : {"panel_by", "series_by"})
  {
    const std::string& key = std::string(by) == "panel_by" ? spec.panel_by : spec.series_by;
    if (!key.empty() && key != "case" && find_parameter(key) == nullptr)
      r.fail(*study->get(by), fmt::format("study.{} = \"{}\" is neither \"case\" nor a parameter (its full key, e.g. "
                                          "\"material.rolling_friction\"; `shearbox params` lists them)", by, key));
  }

  const fs::path dir = absolute.parent_path();
  if (const toml::node* include = study->get("include"))
  {
    const toml::array* files = include->as_array();
    if (files == nullptr || files->empty())
      r.fail(*include, "study.include must be a list of study files, e.g. include = [\"calibration_quick.toml\"]");
    for (const char* alone : {"base", "seeds", "replicates", "keep", "figure", "panel_by", "series_by"})
      if (study->get(alone) != nullptr)
        r.fail(*study->get(alone), fmt::format("a study that includes others has no {} of its own (each included "
                                               "study says its own)", alone));
    for (const char* table : {"set", "grid", "case"})
      if (root.get(table) != nullptr)
        r.fail(*root.get(table), fmt::format("a study that includes others has no [{}] of its own", table));
    including.push_back(absolute);
    std::set<std::string> names;
    for (const toml::node& f : *files)
    {
      if (!f.is_string())
        r.fail(f, "study.include must list file names in quotes");
      StudySpec part = load(dir / f.as_string()->get(), including);
      if (!names.insert(part.name).second)
        r.fail(f, fmt::format("two included studies are named '{}': their cases would share a directory", part.name));
      spec.parts.push_back(std::move(part));
    }
    including.pop_back();
    return spec;
  }

  const std::string base = r.text(*study, "base");
  if (base.empty())
    r.fail(*study, "study.base is missing: the configuration every case starts from, e.g. base = \"../configs/calibration_160kPa_x3.toml\"");
  spec.base = (dir / base).lexically_normal();
  if (!fs::exists(spec.base))
    r.fail(*study->get("base"), fmt::format("study.base '{}' does not exist (looked for {})", base, spec.base.string()));

  if (const toml::node* seeds = study->get("seeds"))
  {
    const toml::array* list = seeds->as_array();
    if (list == nullptr || list->empty())
      r.fail(*seeds, "study.seeds must be a list of packing seeds, e.g. seeds = [1, 2, 3]");
    for (const toml::node& s : *list)
    {
      if (!s.is_integer() || s.as_integer()->get() < 0)
        r.fail(s, "study.seeds must hold whole numbers >= 0");
      spec.seeds.push_back(s.as_integer()->get());
    }
    if (std::set<std::int64_t>(spec.seeds.begin(), spec.seeds.end()).size() != spec.seeds.size())
      r.fail(*seeds, "study.seeds lists a seed twice: the replicates would be the same packing");
  }
  if (const toml::node* replicates = study->get("replicates"))
  {
    if (study->get("seeds") != nullptr)
      r.fail(*replicates, "give study.seeds or study.replicates, not both");
    if (!replicates->is_integer() || replicates->as_integer()->get() < 1 || replicates->as_integer()->get() > 10000)
      r.fail(*replicates, "study.replicates must be a whole number from 1 to 10000 (seeds 1, 2, ... N)");
    for (std::int64_t k = 1; k <= replicates->as_integer()->get(); ++k)
      spec.seeds.push_back(k);
  }
  if (const toml::node* keep = study->get("keep"))
  {
    const toml::array* list = keep->as_array();
    if (list == nullptr)
      r.fail(*keep, "study.keep must be a list, e.g. keep = [\"curves\", \"results\"]");
    spec.keep = {false, false, false};
    for (const toml::node& k : *list)
    {
      const std::string what = k.is_string() ? k.as_string()->get() : "";
      if (what == "results")
        spec.keep.results = true;
      else if (what == "snapshots")
        spec.keep.results = spec.keep.snapshots = true;
      else if (what == "curves")
        spec.keep.curves = true;
      else
        r.fail(k, "study.keep takes \"results\" (results.h5), \"snapshots\" (results.h5 with its snapshots) and \"curves\" (curves.csv)");
    }
  }

  if (const toml::node* set = root.get("set"))
  {
    if (!set->is_table())
      r.fail(*set, "[set] must be a table of parameter values");
    r.overrides(*set->as_table(), "", spec.fixed);
  }
  if (const toml::node* grid = root.get("grid"))
  {
    if (!grid->is_table())
      r.fail(*grid, "[grid] must be a table of parameter lists");
    spec.grid = r.grid_in_file_order(*grid->as_table());
    for (const auto& [key, values] : spec.grid)
    {
      if (key == "specimen.seed" && !spec.seeds.empty())
        r.fail(*grid, "the grid varies specimen.seed and study.seeds (or replicates) sets it too: give the packings "
                      "one way");
      for (const auto& [fixed, value] : spec.fixed)
        if (fixed == key)
          r.fail(*grid, fmt::format("the grid varies {} and [set] fixes it too: give it one way", key));
    }
  }
  for (const auto& [key, value] : spec.fixed)
    if (key == "specimen.seed" && !spec.seeds.empty())
      r.fail(*root.get("set"), "[set] fixes specimen.seed and study.seeds (or replicates) gives the packings: give "
                               "them one way");
  if (const toml::node* cases = root.get("case"))
  {
    const toml::array* list = cases->as_array();
    if (list == nullptr || !list->is_array_of_tables())
      r.fail(*cases, "cases are written as [[case]] tables, each with a name and parameter values");
    std::set<std::string> names;
    for (const toml::node& c : *list)
    {
      const toml::table& t = *c.as_table();
      NamedCase named;
      const toml::node* name = t.get("name");
      if (name == nullptr || !name->is_string() || !plain_name(name->as_string()->get()))
        r.fail(c, "each [[case]] needs name = \"...\", a plain name (letters, digits, _ - . + =)");
      named.name = name->as_string()->get();
      if (!names.insert(named.name).second)
        r.fail(c, fmt::format("two cases are named '{}'", named.name));
      r.overrides(t, "", named.overrides, {"name"});
      for (const auto& [key, value] : named.overrides)
      {
        if (key == "specimen.seed" && !spec.seeds.empty())
          r.fail(c, fmt::format("case '{}' sets specimen.seed and study.seeds (or replicates) gives the packings: give "
                                "them one way", named.name));
        for (const auto& [varied, values] : spec.grid)
          if (varied == key)
            r.fail(c, fmt::format("case '{}' sets {}, which the grid varies: the grid would win; give it one way",
                                  named.name, key));
      }
      spec.cases.push_back(std::move(named));
    }
  }
  return spec;
}
} // namespace

StudySpec load_study(const std::filesystem::path& file)
{
  std::vector<fs::path> including;
  return load(file, including);
}
} // namespace shearbox
