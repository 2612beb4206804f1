#include "contact/law_registry.hpp"

#include "util/error.hpp"

#include <fmt/format.h>

#include <functional>
#include <map>

namespace shearbox
{
namespace
{
struct Coefficients
{
  double friction;
  double rolling_friction;
  double normal_damping;
  double shear_damping;
};

template <class Slot>
using Factory = std::function<Slot(const Coefficients&)>;

template <class Slot>
Slot make_slot(const std::map<std::string, Factory<Slot>>& table, const std::string& slot,
               const std::string& name, const Coefficients& c)
{
  auto it = table.find(name);
  if (it == table.end())
    throw ConfigError(fmt::format("contact.{} = {}: no such law", slot, name));
  return it->second(c);
}
} // namespace

ContactLaw make_contact_law(const Parameters& p, ContactKind kind)
{
  const bool wall = kind == ContactKind::ParticleWall;
  const Coefficients c{
    p.real(wall ? "material.wall_friction" : "material.friction"),
    p.real(wall ? "material.wall_rolling_friction" : "material.rolling_friction"),
    p.real("material.normal_damping"), p.real("material.shear_damping")};

  static const std::map<std::string, Factory<ContactLaw::Normal>> normal{
    {"linear", [](const Coefficients&) { return NormalLinear{}; }}};
  static const std::map<std::string, Factory<ContactLaw::Damping>> damping{
    {"none", [](const Coefficients&) { return NoDamping{}; }},
    {"viscous",
     [](const Coefficients& k) -> ContactLaw::Damping
     {
       // Zero ratios make the dashpots vanish; skip their cost entirely.
       if (k.normal_damping == 0.0 && k.shear_damping == 0.0)
         return NoDamping{};
       return ViscousDamping{k.normal_damping, k.shear_damping};
     }}};
  static const std::map<std::string, Factory<ContactLaw::Tangential>> tangential{
    {"coulomb", [](const Coefficients& k) { return TangentialCoulomb{k.friction}; }}};
  static const std::map<std::string, Factory<ContactLaw::Rolling>> rolling{
    {"none", [](const Coefficients&) { return NoRolling{}; }},
    {"linear", [](const Coefficients& k) { return RollingLinear{k.rolling_friction}; }}};

  return ContactLaw{make_slot(normal, "normal", p.text("contact.normal"), c),
                    make_slot(damping, "damping", p.text("contact.damping"), c),
                    make_slot(tangential, "tangential", p.text("contact.tangential"), c),
                    make_slot(rolling, "rolling", p.text("contact.rolling"), c)};
}
} // namespace shearbox
