#pragma once
// Everything a direct shear run needs to continue: the parameters it runs, the engine state, the
// protocol's progress and what it recorded so far, with the time step (io/checkpoint_file stores
// it).
#include "io/parameters.hpp"
#include "protocol/protocol_progress.hpp"
#include "protocol/run_result.hpp"
#include "state/simulation_state.hpp"

namespace shearbox
{
struct RunCheckpoint
{
  Parameters parameters;
  SimulationState state;
  ProtocolProgress progress;
  RunResult result; ///< what was recorded so far; info.time_step is the run's time step
};
} // namespace shearbox
