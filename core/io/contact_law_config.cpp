#include "io/contact_law_config.hpp"

#include "util/error.hpp"

#include <stdexcept>

namespace shearbox
{
ContactLaw make_contact_law(const Parameters& p, ContactKind kind)
{
  const bool wall = kind == ContactKind::ParticleWall;
  const LawNames names{p.text("contact.normal"), p.text("contact.damping"),
                       p.text("contact.tangential"), p.text("contact.rolling")};
  const LawCoefficients coefficients{
    p.real(wall ? "material.wall_friction" : "material.friction"),
    p.real(wall ? "material.wall_rolling_friction" : "material.rolling_friction"),
    p.real("material.normal_damping"), p.real("material.shear_damping")};
  try
  {
    return make_contact_law(names, coefficients);
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError(e.what());
  }
}
} // namespace shearbox
