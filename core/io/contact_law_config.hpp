#pragma once
// The contact laws a run's parameters ask for: the contact.* names with the material.*
// coefficients, for particle-particle and particle-wall contacts.
#include "contact/law_registry.hpp"
#include "integrate/time_step.hpp"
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
ContactLaw make_contact_law(const Parameters& parameters, ContactKind kind);

/// The damping ratios of the dashpots the contact.* laws switch on, for the stable time step.
DashpotRatios dashpot_ratios(const Parameters& parameters);
} // namespace shearbox
