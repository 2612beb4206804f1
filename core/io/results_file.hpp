#pragma once
// The HDF5 results file (layout in docs/results_format.md). Written to a temporary file beside the
// target and renamed into place only when complete, so an interrupted run never leaves a corrupt or
// half-overwritten result; an existing result is replaced only when asked to. Several threads may
// write and read results files at once.
#include "io/curves_csv.hpp" // write_curves_csv, which callers have always found here
#include "protocol/run_result.hpp"

#include <filesystem>

namespace shearbox
{
/// Writes `result` to `path` atomically (temp file + rename). Throws ResultsFileError if `path`
/// exists and `overwrite` is false, or if writing fails (the temp file is removed then).
void write_results(const std::filesystem::path& path, const RunResult& result, bool overwrite);

/// Reads a results file written by write_results. Throws ResultsFileError naming the file and the
/// problem (missing, not HDF5, not a shearbox file, missing dataset, inconsistent sizes).
RunResult read_results(const std::filesystem::path& path);
} // namespace shearbox
