#pragma once
// What a study keeps of each case in DIR/cases/<name>/status.toml: how it ended and the numbers
// of its curve. Small and written last, so it is what a resumed study and the index read.
#include "measure/curve_summary.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace shearbox
{
struct CaseRecord
{
  std::string status;       ///< "complete", "failed" or "interrupted"
  std::string error;        ///< why it failed (empty otherwise)
  double wall_seconds = 0.0; ///< of its last run (a resumed case: since it was continued)
  std::int64_t particles = 0;
  std::int64_t steps = 0;
  std::string finished;     ///< ISO 8601 UTC time the record was written
  std::string warnings;     ///< the run's warnings, one per line (RunInfo::warnings)
  CurveSummary summary;     ///< of a complete case

  /// A case a study leaves alone: complete, or failed unless failed cases are to be run again.
  [[nodiscard]] bool settled(bool retry_failed) const
  {
    return status == "complete" || (status == "failed" && !retry_failed);
  }
};

/// Writes the record atomically. Throws ResultsFileError.
void write_case_record(const std::filesystem::path& path, const CaseRecord& record);

/// The record, or nothing if there is no file (a case that never ended) or it cannot be used: not
/// TOML, no status, or complete without every number of its summary. Then `why`, if given, says
/// which (it is emptied when there is no file or the record is whole).
std::optional<CaseRecord> read_case_record(const std::filesystem::path& path, std::string* why = nullptr);

/// What a study makes of a case's status.toml: its record; one that cannot be used read as a
/// failed case that says so (a study neither takes its numbers nor runs it again over its files
/// unless failed cases are to be retried); nothing when the case never ended.
std::optional<CaseRecord> read_case_outcome(const std::filesystem::path& path);
} // namespace shearbox
