#pragma once
// Reading a run configuration: a TOML file whose tables are the parameter sections
// ([material], [specimen], [box], [test], [solver], [output]), then `--set key=value` overrides.
#include "io/parameters.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// Parses `path` into Parameters (defaults for keys it does not mention). Throws ConfigError naming
/// the file, line, key and problem (missing file, TOML syntax, unknown key, wrong type or range).
Parameters load_config(const std::filesystem::path& path);

/// Same, from TOML text; `origin` names the source in messages.
Parameters parse_config(const std::string& toml_text, const std::string& origin);

/// Applies "key=value" overrides in order. Throws ConfigError for a malformed or invalid override.
void apply_overrides(Parameters& parameters, const std::vector<std::string>& overrides);

/// The parameters as a TOML document with doc comments (used by `shearbox params --toml`).
std::string to_toml(const Parameters& parameters);
} // namespace shearbox
