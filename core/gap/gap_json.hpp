#pragma once
// gap.json: a gap diagnosis for other programs and for the desktop app (docs/gap.md lists its
// fields). Numbers a diagnosis does not have (a feature the lab does not give) are left out,
// never written as NaN.
#include "gap/gap_diagnosis.hpp"

#include <string>

namespace shearbox
{
std::string gap_json(const GapDiagnosis& diagnosis);
} // namespace shearbox
