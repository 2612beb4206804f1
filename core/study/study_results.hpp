#pragma once
// A study's output directory read back for the report: each case's place (case.toml), its
// configuration, how it ended and its curve, whatever study file made it.
#include "io/parameters.hpp"
#include "study/case_record.hpp"
#include "study/study_spec.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace shearbox
{
struct CaseResult
{
  std::filesystem::path dir;
  std::size_t index = 0;
  std::string name, study, case_name, figure, panel_by, series_by;
  Overrides varied;
  Parameters parameters;          ///< its config.toml
  std::optional<CaseRecord> record;
  std::vector<CurvePoint> curve;  ///< the shear stage, from curves.csv (empty if not kept)
  /// Why a finished case cannot be used as it stands (its config.toml or curves.csv unreadable);
  /// empty when nothing is wrong. Such a case is not complete: its numbers are not taken.
  std::string problem;

  [[nodiscard]] bool complete() const { return record && record->status == "complete" && problem.empty(); }
  /// results.h5 with its snapshots, if the study kept them.
  [[nodiscard]] std::filesystem::path results_file() const { return dir / "results.h5"; }
  /// The value a case was run at: a varied one, or else its configuration's.
  [[nodiscard]] ParameterValue value(const std::string& key) const;
};

/// Every case under DIR/cases (found by its case.toml), in index order. Throws ResultsFileError
/// naming DIR if it holds no case; a case whose files cannot be read is returned without them.
std::vector<CaseResult> load_study_results(const std::filesystem::path& out);

/// The cases of the study as it last ran, as DIR/study.csv lists them: each takes its index (K)
/// from there, and a case not listed (left by an earlier study file in the same DIR) gets a
/// problem, so that its numbers are not taken. Without an index nothing changes.
void keep_to_the_index(std::vector<CaseResult>& cases, const std::filesystem::path& out);
} // namespace shearbox
