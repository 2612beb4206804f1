#include "contact/law_registry.hpp"

#include <functional>
#include <stdexcept>
#include <utility>

namespace shearbox
{
namespace
{
template <class Slot>
using Table = std::vector<std::pair<std::string, std::function<Slot(const LawCoefficients&)>>>;

const Table<ContactLaw::Normal>& normal_laws()
{
  static const Table<ContactLaw::Normal> table{
    {"linear", [](const LawCoefficients&) { return NormalLinear{}; }}};
  return table;
}

const Table<ContactLaw::Damping>& damping_laws()
{
  static const Table<ContactLaw::Damping> table{
    {"viscous",
     [](const LawCoefficients& k) -> ContactLaw::Damping
     {
       // Zero ratios make the dashpots vanish; skip their cost entirely.
       if (k.normal_damping == 0.0 && k.shear_damping == 0.0)
         return NoDamping{};
       return ViscousDamping{k.normal_damping, k.shear_damping};
     }},
    {"none", [](const LawCoefficients&) { return NoDamping{}; }}};
  return table;
}

const Table<ContactLaw::Tangential>& tangential_laws()
{
  static const Table<ContactLaw::Tangential> table{
    {"coulomb", [](const LawCoefficients& k) { return TangentialCoulomb{k.friction}; }}};
  return table;
}

const Table<ContactLaw::Rolling>& rolling_laws()
{
  static const Table<ContactLaw::Rolling> table{
    {"linear", [](const LawCoefficients& k) { return RollingLinear{k.rolling_friction}; }},
    {"linear_damped",
     [](const LawCoefficients& k)
     { return RollingLinearDamped{RollingLinear{k.rolling_friction}, k.rolling_damping}; }},
    {"none", [](const LawCoefficients&) { return NoRolling{}; }}};
  return table;
}

const Table<ContactLaw::Cohesion>& cohesion_laws()
{
  static const Table<ContactLaw::Cohesion> table{
    {"none", [](const LawCoefficients&) { return NoCohesion{}; }},
    {"capillary",
     [](const LawCoefficients& k)
     {
       return CapillaryBridge{k.surface_tension, k.contact_angle, k.bridge_volume_ratio,
                              k.largest_radius};
     }}};
  return table;
}

template <class Slot>
std::vector<std::string> names_of(const Table<Slot>& table)
{
  std::vector<std::string> names;
  for (const auto& [name, make] : table)
    names.push_back(name);
  return names;
}

template <class Slot>
Slot make(const Table<Slot>& table, const char* slot, const std::string& name, const LawCoefficients& k)
{
  for (const auto& [known, factory] : table)
    if (known == name)
      return factory(k);
  throw std::invalid_argument(std::string("contact.") + slot + " = " + name + ": no such law");
}
} // namespace

const std::vector<std::string>& law_names(LawSlot slot)
{
  static const std::vector<std::string> normal = names_of(normal_laws());
  static const std::vector<std::string> damping = names_of(damping_laws());
  static const std::vector<std::string> tangential = names_of(tangential_laws());
  static const std::vector<std::string> rolling = names_of(rolling_laws());
  static const std::vector<std::string> cohesion = names_of(cohesion_laws());
  switch (slot)
  {
    case LawSlot::Normal: return normal;
    case LawSlot::Damping: return damping;
    case LawSlot::Tangential: return tangential;
    case LawSlot::Rolling: return rolling;
    case LawSlot::Cohesion: return cohesion;
  }
  return normal;
}

ContactLaw make_contact_law(const LawNames& names, const LawCoefficients& k)
{
  return ContactLaw{make(normal_laws(), "normal", names.normal, k),
                    make(damping_laws(), "damping", names.damping, k),
                    make(tangential_laws(), "tangential", names.tangential, k),
                    make(rolling_laws(), "rolling", names.rolling, k),
                    make(cohesion_laws(), "cohesion", names.cohesion, k)};
}
} // namespace shearbox
