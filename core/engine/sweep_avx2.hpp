#pragma once
// Two AVX2 kernels of the sweep (Simulation::compute_and_move), four at a time in AVX2 lanes:
// the pair contacts of a block of owner spheres under the reference study's law (linear normal
// spring, Coulomb friction, rolling resistance linear; no dashpots, no cohesion), and the lone
// spheres' central-difference update. Each does, lane by lane, exactly the arithmetic of the
// scalar code (Simulation::sum_own_pairs with that law, Simulation::move_sphere), operation
// for operation and in the same order (no fused multiply-add: its source file is built with
// -mavx2 and -ffp-contract=off), so the results are bit-identical to the scalar loops'
// (tests/test_sweep_avx2.cpp).
//
// The interface is plain arrays: the file built for AVX2 includes neither Eigen nor the engine,
// so no inline function of theirs is compiled there with instructions another CPU may lack.
#include <cstddef>
#include <cstdint>

namespace shearbox::sweep_avx2
{
/// The law's numbers (ContactStiffness, TangentialCoulomb, RollingLinear, the time step).
struct RollingLinearLaw
{
  double emod = 0.0;
  double stiffness_ratio = 1.0;
  double friction = 0.0;
  double rolling_friction = 0.0;
  double dt = 0.0;
};

/// The engine's arrays, as doubles: a Vec3 is 3, a ContactHistory 7 (shear force, rolling
/// moment, capillary bridge) and a pair result 7 (force on the owner, torque on the partner,
/// normal force).
struct Arrays
{
  const double* position = nullptr; ///< per sphere
  const double* velocity = nullptr;
  const double* spin = nullptr;
  const double* radius = nullptr;
  const std::uint32_t* begin = nullptr; ///< the pair table's CSR offsets by owner
  const std::uint32_t* other = nullptr; ///< partner of each pair
  std::uint8_t* touching = nullptr;     ///< per pair
  double* history = nullptr;            ///< per pair
  double* results = nullptr;            ///< per pair
  double* force = nullptr;              ///< per sphere: the sum over its own pairs (written)
  double* torque = nullptr;
};

/// A lone sphere's motion arrays (Bodies), as doubles: a Vec3 is 3.
struct MotionArrays
{
  double* position = nullptr;
  double* velocity = nullptr;
  double* spin = nullptr;
  const double* force = nullptr; ///< complete: contacts and gravity
  const double* torque = nullptr;
  const double* inv_mass = nullptr;   ///< 1 per body
  const double* inv_moment = nullptr; ///< 3 per body (principal; a sphere's are equal)
};

/// The most pairs one call takes (the owners of a block together).
inline constexpr std::size_t max_block_pairs = 256;

/// Whether this CPU runs AVX2 and the kernel was built.
[[nodiscard]] bool available();

/// The pairs of owners [first, last) (together at most max_block_pairs): each pair's history,
/// touching flag and result, and each owner's force and torque summed over its pairs in list
/// order. Call only where available().
void sum_own_pairs(const Arrays& arrays, const RollingLinearLaw& law, std::size_t first,
                   std::size_t last);

/// The central-difference update of lone spheres under their complete forces and torques, PFC
/// local damping `alpha` (Simulation::move_sphere): v += damped(F) dt / m, w += damped(T) dt / I,
/// x += v dt, for the whole groups of four in [first, last). Returns the first sphere it left
/// (last minus the remainder), for the caller's scalar update. Call only where available().
[[nodiscard]] std::size_t move_spheres(const MotionArrays& arrays, double dt, double alpha,
                                       std::size_t first, std::size_t last);
} // namespace shearbox::sweep_avx2
