#include "io/contact_law_config.hpp"

#include "util/error.hpp"

#include <stdexcept>
#include <string>

namespace shearbox
{
ContactLaw make_contact_law(const Parameters& p, ContactKind kind)
{
  const bool wall = kind == ContactKind::ParticleWall;
  // The walls are dry: a bridge forms between grains only.
  const LawNames names{p.text("contact.normal"), p.text("contact.damping"),
                       p.text("contact.tangential"), p.text("contact.rolling"),
                       wall ? std::string("none") : p.text("contact.cohesion")};
  LawCoefficients coefficients;
  coefficients.friction = p.real(wall ? "material.wall_friction" : "material.friction");
  coefficients.rolling_friction =
    p.real(wall ? "material.wall_rolling_friction" : "material.rolling_friction");
  coefficients.normal_damping = p.real("material.normal_damping");
  coefficients.shear_damping = p.real("material.shear_damping");
  coefficients.rolling_damping = p.real("material.rolling_damping");
  coefficients.surface_tension = p.real("material.surface_tension");
  coefficients.contact_angle = p.real("material.contact_angle");
  coefficients.bridge_volume_ratio = p.real("material.bridge_volume_ratio");
  coefficients.largest_radius = 0.5 * p.real("specimen.diameter_max") * p.real("specimen.scale");
  try
  {
    return make_contact_law(names, coefficients);
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError(e.what());
  }
}

DashpotRatios dashpot_ratios(const Parameters& p)
{
  DashpotRatios ratios;
  if (p.text("contact.damping") == "viscous")
  {
    ratios.normal = p.real("material.normal_damping");
    ratios.shear = p.real("material.shear_damping");
  }
  if (p.text("contact.rolling") == "linear_damped")
    ratios.rolling = p.real("material.rolling_damping");
  return ratios;
}
} // namespace shearbox
