#pragma once
// What a results file holds below its root: parameters, run facts, the series and the snapshots
// (docs/results_format.md). Shared by the results file and by checkpoints, which carry what a run
// has recorded so far. Call inside a QuietHdf5 scope.
#include "protocol/run_result.hpp"

#include <H5Cpp.h>

#include <cstdint>
#include <string>

namespace shearbox::results_content
{
void write(H5::Group& root, const RunResult& result);
/// `format_version` is the results format the content was written in.
RunResult read(const H5::Group& root, std::int64_t format_version);
/// Why `result` could not be read back once written (so it is refused before writing), or "".
std::string problem(const RunResult& result);
} // namespace shearbox::results_content
