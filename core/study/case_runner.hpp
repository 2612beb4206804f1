#pragma once
// Runs one case of a study into its own directory, as `shearbox run --resume` would: the resolved
// configuration in config.toml, a checkpoint every output.checkpoint_interval seconds, and at the
// end results.h5, curves.csv, summary.json (what the study keeps) and status.toml. A case found
// half done continues from its checkpoint; one of another configuration is refused, never
// overwritten.
#include "io/parameters.hpp"
#include "protocol/run_observer.hpp"
#include "study/case_record.hpp"
#include "study/study_cases.hpp"

#include <filesystem>

namespace shearbox
{
/// The files of a case's directory.
struct CaseFiles
{
  std::filesystem::path dir, config, results, curves, summary, checkpoint, record, log, description;
  explicit CaseFiles(const std::filesystem::path& case_dir);
};

/// Why the finished case in `files` is not the case the study now describes (its file was edited
/// since it ran), as an error naming the directory and what differs; empty when it is that case.
/// `wanted` is the study's configuration of it (or why that is invalid).
std::string finished_case_mismatch(const CaseFiles& files, const ResolvedCase& wanted);

/// Writes files.description (case.toml), what the report needs to place a case: index, name,
/// study, [[case]] name, figure, panel_by, series_by and the varied values. Left alone when it
/// already says so; rewritten when the case's place has moved (a case added before it in the
/// study file, or a finished case brought from another study's output).
void describe_case(const StudyCase& c, const CaseFiles& files);

/// Runs (or continues) `c` with `parameters` into `files.dir`. A stop request of `observer` ends it
/// with status "interrupted" and a checkpoint; a diverging or otherwise failing run ends with
/// "failed" and its reason. Throws ConfigError or ResultsFileError only for a directory that holds
/// another configuration or cannot be written. The record is also written to files.record.
CaseRecord run_case(const StudyCase& c, const Parameters& parameters, const CaseFiles& files, RunObserver& observer);

/// Gives `c` the results of `source`, a complete case of the same configuration keeping the same
/// outputs, by linking (or copying) its files into `files.dir`: a study that holds one test twice
/// (a calibration case that is also a sweep's middle value) computes it once. Throws ConfigError
/// for a directory of another configuration, ResultsFileError when a file cannot be copied.
CaseRecord copy_case(const StudyCase& c, const Parameters& parameters, const CaseFiles& source, const CaseFiles& files);
} // namespace shearbox
