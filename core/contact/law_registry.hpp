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
  Rolling
};

/// The law chosen for each slot, by name.
struct LawNames
{
  std::string normal = "linear";
  std::string damping = "none";
  std::string tangential = "coulomb";
  std::string rolling = "none";
};

/// The coefficients the laws take.
struct LawCoefficients
{
  double friction = 0.0;         ///< mu
  double rolling_friction = 0.0; ///< mu_r
  double normal_damping = 0.0;   ///< beta_n
  double shear_damping = 0.0;    ///< beta_s
};

/// The names a slot accepts, in table order.
const std::vector<std::string>& law_names(LawSlot slot);

/// Builds the named laws with the coefficients. Throws std::invalid_argument naming the slot and
/// the name for a name not in the table.
ContactLaw make_contact_law(const LawNames& names, const LawCoefficients& coefficients);
} // namespace shearbox
