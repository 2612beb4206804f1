#pragma once
// A TOML value as a parameter value: shared by run configs and study files, which both hold
// parameter values in TOML (a number, a flag, a text, a list of numbers).
#include "io/parameters.hpp"

#include <toml++/toml.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace shearbox
{
/// The node as a ParameterValue; throws ConfigError naming `key` for a table, a date or a list of
/// anything but numbers.
ParameterValue toml_to_value(const toml::node& node, const std::string& key);

/// A parameter's value as a file holds it (`origin`: the file, for the message): toml_to_value,
/// then set on scratch parameters, so that an unknown key or a value of the wrong kind is refused
/// with ConfigError "ORIGIN:LINE: why".
ParameterValue checked_parameter(const std::string& origin, const toml::node& node, const std::string& key);

/// Every parameter value of a table (a study's [set], a candidate's set), nested tables flattened
/// into dotted keys under `prefix`, each checked as checked_parameter does; the top-level keys in
/// `skip` are left out.
void flatten_parameters(const std::string& origin, const toml::table& table, const std::string& prefix,
                        std::vector<std::pair<std::string, ParameterValue>>& out,
                        const std::set<std::string>& skip = {});

/// The value as a TOML node (the inverse, for files shearbox writes).
void insert_value(toml::table& table, const std::string& key, const ParameterValue& value);
} // namespace shearbox
