#pragma once
// The inertial number of a shear test, I = gamma_dot d sqrt(rho / sigma_n) (GDR MiDi 2004, Eur.
// Phys. J. E 14): the ratio of the time a grain needs to rearrange under the confining stress to
// the time the shear gives it. Below about 1e-3 the response is quasi-static: shearing slower
// changes the curves no more.
#include "io/parameters.hpp"

namespace shearbox
{
/// I for a test's parameters, with gamma_dot = v / h (h the specimen height, `height` if given,
/// else box.height), d the mean diameter (with the scale factor) and rho the inertial density
/// (with density scaling).
double inertial_number(const Parameters& parameters, double height = 0.0);

/// Shearing with I above this is not quasi-static.
inline constexpr double quasi_static_inertial_number = 1e-3;
} // namespace shearbox
