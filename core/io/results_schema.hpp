#pragma once
// What a shearbox results file holds, shared by the writer and the reader so that whatever is
// written reads back: the format's name and version, the names of snapshot groups, the consistency
// rules of snapshots and curves, and the run facts stored under /run (docs/results_format.md).
#include "protocol/run_result.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

namespace shearbox::results_schema
{
inline constexpr const char* format_name = "shearbox-results";
/// 2: snapshots hold particles/id (version 1 files are read with ids equal to the rows).
inline constexpr std::int64_t format_version = 2;

/// "0000", "0001", ...: the group of snapshot `index` under /snapshots.
std::string snapshot_name(std::size_t index);

/// Series columns stored as i64 rather than f64.
bool is_integer_column(std::string_view name);

/// Why `snapshot` cannot be stored (arrays of different lengths, ids out of range), or "".
std::string snapshot_problem(const Snapshot& snapshot);

/// Why snapshot `later` cannot follow snapshot `earlier` (taken before it in steps or time), or "".
std::string snapshot_order_problem(const Snapshot& earlier, std::size_t earlier_index, const Snapshot& later,
                                   std::size_t later_index);

/// Why `curve` cannot be stored (a stage index that names no stage), or "".
std::string curve_problem(const std::vector<CurvePoint>& curve);

/// One attribute of /run (and its unit in /run_units): the RunInfo member it stores.
struct RunAttribute
{
  using Field = std::variant<std::string RunInfo::*, std::int64_t RunInfo::*, double RunInfo::*>;
  const char* name;
  const char* unit;
  Field field;
  /// Added after files were first written: a file without it reads as zero (text: empty).
  bool absent_reads_as_zero = false;
};

/// Every RunInfo member, in file order.
const std::array<RunAttribute, 15>& run_attributes();
} // namespace shearbox::results_schema
