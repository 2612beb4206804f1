#include "io/toml_value.hpp"

#include "util/error.hpp"

#include <fmt/format.h>

#include <type_traits>

namespace shearbox
{
ParameterValue checked_parameter(const std::string& origin, const toml::node& node, const std::string& key)
{
  try
  {
    const ParameterValue v = toml_to_value(node, key);
    Parameters scratch;
    scratch.set(key, v);
    return scratch.value(key);
  }
  catch (const ConfigError& e)
  {
    throw ConfigError(fmt::format("{}:{}: {}", origin, node.source().begin.line, e.what()));
  }
}

void flatten_parameters(const std::string& origin, const toml::table& table, const std::string& prefix,
                        std::vector<std::pair<std::string, ParameterValue>>& out,
                        const std::set<std::string>& skip)
{
  for (const auto& [name, node] : table)
  {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (skip.count(key) != 0)
      continue;
    if (const toml::table* sub = node.as_table())
    {
      flatten_parameters(origin, *sub, key, out);
      continue;
    }
    out.emplace_back(key, checked_parameter(origin, node, key));
  }
}

ParameterValue toml_to_value(const toml::node& node, const std::string& key)
{
  if (auto v = node.as_floating_point())
    return v->get();
  if (auto v = node.as_integer())
    return v->get();
  if (auto v = node.as_boolean())
    return v->get();
  if (auto v = node.as_string())
    return v->get();
  if (auto arr = node.as_array())
  {
    std::vector<double> list;
    for (const toml::node& item : *arr)
    {
      if (auto f = item.as_floating_point())
        list.push_back(f->get());
      else if (auto i = item.as_integer())
        list.push_back(double(i->get()));
      else
        throw ConfigError(fmt::format("{} must be a list of numbers", key));
    }
    return list;
  }
  throw ConfigError(fmt::format("{} has a value of a kind shearbox does not read", key));
}

void insert_value(toml::table& table, const std::string& key, const ParameterValue& value)
{
  std::visit(
    [&](const auto& v)
    {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, std::vector<double>>)
      {
        toml::array a;
        for (double x : v)
          a.push_back(x);
        table.insert_or_assign(key, std::move(a));
      }
      else
        table.insert_or_assign(key, v);
    },
    value);
}
} // namespace shearbox
