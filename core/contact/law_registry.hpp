#pragma once
// The one table that maps slot law names (the contact.* parameters) to law objects. Adding a law:
// write its struct, add it to the slot's variant in contact_law.hpp and a line here.
#include "contact/contact_law.hpp"
#include "io/parameters.hpp"

namespace shearbox
{
/// Which pair of surfaces a law is for: particle-wall contacts take the wall friction values.
enum class ContactKind
{
  ParticleParticle,
  ParticleWall
};

/// Builds the law named by the contact.* parameters with the material.* coefficients.
/// Throws ConfigError for an unknown name.
ContactLaw make_contact_law(const Parameters& parameters, ContactKind kind);
} // namespace shearbox
