#pragma once
// The one table that maps slot law names to law objects. Adding a law: write its struct, add it
// to the slot's variant in contact_law.hpp and a line to the slot's table in law_registry.cpp; the
// parameter table (contact.* keys) offers the names listed here.
#include "contact/contact_law.hpp"

#include <string>
#include <vector>

namespace shearbox
{
enum class LawSlot
{
  Normal,
  Damping,
  Tangential,
  Rolling,
  Cohesion
};

/// The law chosen for each slot, by name.
struct LawNames
{
  std::string normal = "linear";
  std::string damping = "none";
  std::string tangential = "coulomb";
  std::string rolling = "none";
  std::string cohesion = "none";
};

/// The coefficients the laws take.
struct LawCoefficients
{
  double friction = 0.0;         ///< mu
  double rolling_friction = 0.0; ///< mu_r
  double normal_damping = 0.0;   ///< beta_n
  double shear_damping = 0.0;    ///< beta_s
  double rolling_damping = 0.0;  ///< eta_r, of the damped rolling law
  double surface_tension = 0.0;  ///< gamma, N/m, of the capillary bridge
  double contact_angle = 0.0;    ///< theta, rad
  double bridge_volume_ratio = 0.0; ///< V / R^3 of a bridge
  double largest_radius = 0.0;   ///< m, bounds the reach of a cohesive law
};

/// The names a slot accepts, in table order.
const std::vector<std::string>& law_names(LawSlot slot);

/// Builds the named laws with the coefficients. Throws std::invalid_argument naming the slot and
/// the name for a name not in the table.
ContactLaw make_contact_law(const LawNames& names, const LawCoefficients& coefficients);
} // namespace shearbox
