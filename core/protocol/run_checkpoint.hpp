#pragma once
// Everything a direct shear run needs to continue: the parameters it runs, the engine state and
// time step, the protocol's progress and what it recorded so far (io/checkpoint_file stores it).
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
  double time_step = 0.0; ///< s
  ProtocolProgress progress;
  RunResult result;
};
} // namespace shearbox
