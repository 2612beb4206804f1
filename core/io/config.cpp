#include "io/config.hpp"

#include "io/toml_value.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace shearbox
{
namespace
{
std::string where(const std::string& origin, const toml::source_region& src)
{
  return fmt::format("{}:{}", origin, src.begin.line);
}

void read_table(const toml::table& table, const std::string& prefix, const std::string& origin,
                Parameters& parameters)
{
  for (const auto& [name, node] : table)
  {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    const std::string location = where(origin, node.source());
    if (const toml::table* sub = node.as_table())
    {
      read_table(*sub, key, origin, parameters);
      continue;
    }
    try
    {
      parameters.set(key, toml_to_value(node, key));
    }
    catch (const ConfigError& e)
    {
      throw ConfigError(fmt::format("{}: {}", location, e.what()));
    }
  }
}
} // namespace

Parameters parse_config(const std::string& toml_text, const std::string& origin)
{
  toml::table table;
  try
  {
    table = toml::parse(toml_text, origin);
  }
  catch (const toml::parse_error& e)
  {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", origin, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  Parameters parameters;
  read_table(table, "", origin, parameters);
  return parameters;
}

Parameters load_config(const std::filesystem::path& path)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) // a directory opens as a stream and reads as nothing
    throw ConfigError(fmt::format("config file '{}' is a directory", path.string()));
  std::ifstream in(path);
  if (!in)
    throw ConfigError(fmt::format("cannot open config file '{}': {}", path.string(),
                                  std::filesystem::exists(path, ec) ? "not readable" : "no such file"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad())
    throw ConfigError(fmt::format("cannot read config file '{}'", path.string()));
  return parse_config(buffer.str(), path.string());
}

void apply_overrides(Parameters& parameters, const std::vector<std::string>& overrides)
{
  for (const std::string& o : overrides)
  {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(fmt::format("--set '{}': expected key=value, e.g. --set material.friction=0.5", o));
    std::string key = o.substr(0, eq);
    while (!key.empty() && key.back() == ' ')
      key.pop_back();
    try
    {
      parameters.set_from_text(key, o.substr(eq + 1));
    }
    catch (const ConfigError& e)
    {
      throw ConfigError(fmt::format("--set {}: {}", o, e.what()));
    }
  }
}

std::string to_toml(const Parameters& parameters)
{
  std::string out;
  std::string section;
  for (const ParameterSpec& spec : parameter_table())
  {
    const std::string sec = spec.key.substr(0, spec.key.find('.'));
    const std::string name = spec.key.substr(spec.key.find('.') + 1);
    if (sec != section)
    {
      out += fmt::format("{}[{}]\n", section.empty() ? "" : "\n", sec);
      section = sec;
    }
    const ParameterValue& v = parameters.value(spec.key);
    std::string shown = format_value(v);
    if (std::holds_alternative<std::string>(v))
      shown = "\"" + shown + "\"";
    else if (const auto* d = std::get_if<double>(&v))
      shown = fmt::format("{}", *d) + (std::floor(*d) == *d && std::abs(*d) < 1e15 ? ".0" : "");
    out += fmt::format("{} = {}  # [{}] {}\n", name, shown, spec.unit, spec.doc);
  }
  return out;
}
} // namespace shearbox
