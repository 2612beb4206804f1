#pragma once
// A contact law is one choice per slot: normal, damping, tangential, rolling (after the LAMMPS
// GRANULAR design). evaluate_contact() is the one place that fixes the evaluation order every law
// relies on: normal -> normal dashpot -> tangential spring with Coulomb limit -> shear dashpot ->
// rolling. The force loop visits the law once and runs a loop compiled for that combination.
#include "contact/damping_viscous.hpp"
#include "contact/normal_linear.hpp"
#include "contact/rolling_linear.hpp"
#include "contact/tangential_coulomb.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

namespace shearbox
{
struct ContactLaw
{
  using Normal = std::variant<NormalLinear>;
  using Damping = std::variant<NoDamping, ViscousDamping>;
  using Tangential = std::variant<TangentialCoulomb>;
  using Rolling = std::variant<NoRolling, RollingLinear>;

  Normal normal;
  Damping damping;
  Tangential tangential;
  Rolling rolling;

  /// Calls f(normal, damping, tangential, rolling) with the concrete slot laws.
  template <class F>
  decltype(auto) visit(F&& f) const
  {
    return std::visit(std::forward<F>(f), normal, damping, tangential, rolling);
  }

  /// Calls f(law) with a ResolvedLaw: the same law with every slot's type known at compile time.
  template <class F>
  decltype(auto) resolve(F&& f) const;

  /// How far beyond touching (m, gap between the surfaces) the law still acts: the neighbour
  /// lists must list a pair that close. 0 for laws that act only while the spheres overlap.
  [[nodiscard]] double interaction_range() const;
};

/// A slot law that acts beyond touching (an adhesive one) says how far with interaction_range().
template <class Slot>
constexpr double slot_interaction_range(const Slot& slot)
{
  if constexpr (requires { slot.interaction_range(); })
    return slot.interaction_range();
  else
    return 0.0;
}

template <class N, class D, class T, class R>
inline ContactResult evaluate_contact(const N& normal, const D& damping, const T& tangential,
                                      const R& rolling, const ContactGeometry& g,
                                      ContactHistory& history)
{
  ContactResult out;
  out.normal_force = normal.force(g);
  const double normal_speed = g.relative_velocity.dot(g.normal);
  const Vec3 tangential_velocity = g.relative_velocity - normal_speed * g.normal;
  const Vec3 normal_dashpot = damping.normal(g, normal_speed);
  const bool sliding =
    tangential.update(g, tangential_velocity, out.normal_force, history.shear_force);
  const Vec3 shear_dashpot = sliding ? Vec3::Zero() : damping.shear(g, tangential_velocity);
  rolling.update(g, out.normal_force, history.rolling_moment);
  out.force = out.normal_force * g.normal + normal_dashpot + history.shear_force + shear_dashpot;
  out.moment = history.rolling_moment;
  return out;
}

/// A contact law whose slots are concrete types, so a force loop compiles for that combination.
template <class N, class D, class T, class R>
struct ResolvedLaw
{
  const N& normal;
  const D& damping;
  const T& tangential;
  const R& rolling;

  /// Only dashpots use the effective mass; without them the force loops skip its division.
  static constexpr bool needs_effective_mass = !std::is_same_v<D, NoDamping>;

  ContactResult operator()(const ContactGeometry& g, ContactHistory& history) const
  {
    return evaluate_contact(normal, damping, tangential, rolling, g, history);
  }

  /// See ContactLaw::interaction_range(); a compile-time zero for laws acting only in overlap.
  [[nodiscard]] double interaction_range() const
  {
    return std::max({slot_interaction_range(normal), slot_interaction_range(damping),
                     slot_interaction_range(tangential), slot_interaction_range(rolling)});
  }
};

template <class F>
decltype(auto) ContactLaw::resolve(F&& f) const
{
  return visit(
    [&](const auto& n, const auto& d, const auto& t, const auto& r)
    {
      using Law = ResolvedLaw<std::decay_t<decltype(n)>, std::decay_t<decltype(d)>,
                              std::decay_t<decltype(t)>, std::decay_t<decltype(r)>>;
      return f(Law{n, d, t, r});
    });
}

inline double ContactLaw::interaction_range() const
{
  return resolve([](const auto& law) { return law.interaction_range(); });
}

/// Convenience for tests and one-off evaluations: dispatches and evaluates one contact.
inline ContactResult evaluate_contact(const ContactLaw& law, const ContactGeometry& g,
                                      ContactHistory& history)
{
  return law.visit([&](const auto& n, const auto& d, const auto& t, const auto& r)
                   { return evaluate_contact(n, d, t, r, g, history); });
}
} // namespace shearbox
