#pragma once
// The index of a study's output directory: DIR/study.json (every case: its index, name, the values
// it varies, status, error, and its curve's numbers) and DIR/study.csv (the same, a row a case, for
// a spreadsheet or a script). Built from the case directories, so any process can rebuild it.
#include "io/parameters.hpp"
#include "study/study_cases.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace shearbox
{
/// The index of one study's output directory, written again whenever a case ends. Each case's
/// configuration is resolved once, and a complete case's is checked against it once for each time
/// the case finished, not at every rewrite (a rewrite still reads every case's status.toml).
class StudyIndex
{
public:
  /// Resolves every case's configuration (one that cannot be resolved makes its complete case
  /// "failed" in the index).
  StudyIndex(std::filesystem::path out, std::string study_file, std::vector<StudyCase> cases);

  /// Writes both files atomically. Throws ResultsFileError.
  void write();

private:
  /// Why case i, complete, is not this study's case (empty if it is), from the check made when it
  /// finished at `finished`.
  const std::string& mismatch(std::size_t i, const std::string& finished);

  std::filesystem::path out_;
  std::string study_file_;
  std::vector<StudyCase> cases_;
  std::vector<ResolvedCase> wanted_;
  std::vector<std::pair<std::optional<std::string>, std::string>> checked_; ///< (finished, mismatch)
};
} // namespace shearbox
