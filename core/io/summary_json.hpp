#pragma once
// A run's result as one JSON object: its status, its parameters and the curve features (SI
// units, each name ending in its unit), for scripts and study tables that read many runs.
#include "protocol/run_result.hpp"

#include <string>

namespace shearbox
{
/// {"status", "particles", "steps", "wall_seconds", "parameters": {key: value},
///  "summary": {peak_shear_stress_Pa, ...}} of a run read from its results file.
std::string summary_json(const RunResult& result);
} // namespace shearbox
