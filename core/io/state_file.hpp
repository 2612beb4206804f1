#pragma once
// A SimulationState in an HDF5 group: bodies, spheres, walls, the contacts that carry state
// (keyed by stable sphere ids) and the clock; every array through the state's for_each_field
// lists, so none is forgotten. Values are stored exactly (f64), so a loaded state continues bit
// for bit. Call inside a QuietHdf5 scope.
#include "state/simulation_state.hpp"

#include <H5Cpp.h>

namespace shearbox
{
void write_state(H5::Group& group, const SimulationState& state);
/// Throws hdf5::FileProblem naming the dataset for a missing or inconsistent part.
SimulationState read_state(const H5::Group& group);
} // namespace shearbox
