#pragma once
// A study: a set of direct shear tests described in one TOML file, as a base configuration and
// the parameter values that vary over it (a grid, a list of named cases, packing seeds), or as a
// gathering of other study files. See docs/studies.md for the format.
#include "io/parameters.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace shearbox
{
/// Parameter values in the order they are applied.
using Overrides = std::vector<std::pair<std::string, ParameterValue>>;

struct NamedCase
{
  std::string name;
  Overrides overrides;
};

/// What each case keeps besides its status and summary (which every case keeps).
struct KeptOutputs
{
  bool results = true;   ///< results.h5
  bool snapshots = true; ///< the snapshots inside results.h5 (force chains, displacements)
  bool curves = true;    ///< curves.csv
};

struct StudySpec
{
  std::filesystem::path file; ///< where it was read from
  std::string name;           ///< unique among gathered studies: the cases' directory
  std::string description;
  std::filesystem::path base; ///< the base configuration (absolute)
  Overrides fixed;            ///< [set]: for every case
  std::vector<std::pair<std::string, std::vector<ParameterValue>>> grid; ///< [grid]: every combination
  std::vector<NamedCase> cases;      ///< [[case]]: each one crossed with the grid
  std::vector<std::int64_t> seeds;   ///< packing seeds (specimen.seed), one replicate each
  KeptOutputs keep;
  /// Free words for the report: the reference figure the study reproduces ("5", "8a", ...) and
  /// the parameter that makes its panels and its series.
  std::string figure, panel_by, series_by;
  std::vector<StudySpec> parts; ///< [study] include = [...]: a gathering of other studies
};

/// Reads a study file; paths in it are relative to its directory. Throws ConfigError naming the
/// file, the line and the problem (unknown key, a grid value that is not a list, an included file
/// that is missing, two gathered studies of one name, a parameter shearbox does not have).
StudySpec load_study(const std::filesystem::path& file);
} // namespace shearbox
