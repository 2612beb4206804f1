#pragma once
// The current time as ISO 8601 UTC ("2026-12-17T07:30:00Z"), for the files shearbox writes.
#include <string>

namespace shearbox
{
std::string iso_time_now();
} // namespace shearbox
