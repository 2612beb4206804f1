#pragma once
// The index of a study's output directory: DIR/study.json (every case: its index, name, the values
// it varies, status, error, and its curve's numbers) and DIR/study.csv (the same, a row a case, for
// a spreadsheet or a script). Built from the case directories, so any process can rebuild it.
#include "study/study_cases.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace shearbox
{
/// The index of one study's output directory, written again whenever a case ends. A complete
/// case's configuration is checked against the study once for each time it finished, not at every
/// rewrite (a study of thousands of cases rewrites its index thousands of times).
class StudyIndex
{
public:
  StudyIndex(std::filesystem::path out, std::string study_file, std::vector<StudyCase> cases);

  /// Writes both files atomically. Throws ResultsFileError.
  void write();

private:
  /// Why a complete case is not this study's case (empty if it is), from the check made when it
  /// finished at `finished`.
  const std::string& mismatch(const StudyCase& c, const std::string& finished);

  std::filesystem::path out_;
  std::string study_file_;
  std::vector<StudyCase> cases_;
  std::map<std::size_t, std::pair<std::string, std::string>> checked_; ///< case index: (finished, mismatch)
};
} // namespace shearbox
