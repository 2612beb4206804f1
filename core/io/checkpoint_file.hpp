#pragma once
// Checkpoints: everything a run needs to continue (protocol/run_checkpoint.hpp) in one HDF5 file,
// written atomically beside the results, so a run of several hours survives Ctrl-C, kill -9 or a
// power cut. The continued run is bit-identical to one that never stopped, which only the engine
// build that wrote the file can promise: a checkpoint of another build, or of other parameters,
// is refused with a message saying which.
#include "protocol/run_checkpoint.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace shearbox
{
/// The digest of this build's engine sources and compile settings (cmake/engine_digest.cmake).
const char* engine_digest();

/// Writes `checkpoint` to `path` through a temporary file and a rename, replacing an older one.
/// Throws ResultsFileError if writing fails (the old checkpoint is then kept).
void write_checkpoint(const std::filesystem::path& path, const RunCheckpoint& checkpoint);

/// Whether `path` is an HDF5 file that says it is a shearbox checkpoint (false for anything else).
bool is_checkpoint_file(const std::filesystem::path& path);

/// Reads a checkpoint. Throws ResultsFileError naming the file and the problem: missing, not a
/// checkpoint, damaged, another format version, or written by another engine build.
RunCheckpoint read_checkpoint(const std::filesystem::path& path);

/// What a checkpoint holds for a reader that does not continue it (`shearbox info`): the results
/// recorded so far and where the run stood, from a checkpoint of any build.
struct CheckpointRecord
{
  RunResult recorded;       ///< with the run's parameters
  ProtocolProgress progress;
  std::string other_build;  ///< why this build cannot continue it; empty when it can
};

/// Reads a checkpoint's record. Throws ResultsFileError naming the file and the problem: missing,
/// not a checkpoint, damaged, or another format version (another build's is read).
CheckpointRecord read_checkpoint_record(const std::filesystem::path& path);

/// The parameters whose values differ between a checkpoint's and a requested run's, except the
/// ones that change no result (solver.threads, output.checkpoint_interval); as "key: a -> b".
std::vector<std::string> differing_parameters(const Parameters& checkpoint, const Parameters& requested);
} // namespace shearbox
