#pragma once
// The snapshots of a results file as ParaView files, since ParaView is what DEM users already
// post-process with: per snapshot a particles, a contacts and a walls .vtp (VTK XML poly data)
// and one .pvd time series per kind, its time being the shear displacement in mm.
#include "measure/snapshot.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearbox::paraview
{
class ExportError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct ExportReport
{
  std::vector<std::filesystem::path> files; ///< every file written, .pvd files first
  std::size_t snapshots = 0;
};

/// Writes into `directory` (created if missing). Refuses to replace existing files of the same
/// names unless `overwrite`. Files are written to a temporary folder first, then moved in.
ExportReport export_snapshots(const std::vector<Snapshot>& snapshots,
                              const std::filesystem::path& directory, bool overwrite);
} // namespace shearbox::paraview
