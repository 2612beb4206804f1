#pragma once
// The index of a study's output directory: DIR/study.json (every case: its index, name, the values
// it varies, status, error, and its curve's numbers) and DIR/study.csv (the same, a row a case, for
// a spreadsheet or a script). Built from the case directories, so any process can rebuild it.
#include "study/study_cases.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// Writes both files atomically. Throws ResultsFileError.
void write_study_index(const std::filesystem::path& out, const std::string& study_file,
                       const std::vector<StudyCase>& cases);
} // namespace shearbox
