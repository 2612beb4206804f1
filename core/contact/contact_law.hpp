#pragma once
// A contact law is one choice per slot: normal, damping, tangential, rolling, cohesion (after the
// LAMMPS GRANULAR design). evaluate_contact() is the one place that fixes the evaluation order
// every law relies on: normal -> cohesion -> normal dashpot -> tangential spring with Coulomb
// limit -> shear dashpot -> rolling spring -> rolling dashpot. The force loop visits the law once
// and runs a loop compiled for that combination.
#include "contact/cohesion_capillary.hpp"
#include "contact/damping_viscous.hpp"
#include "contact/normal_linear.hpp"
#include "contact/rolling_linear.hpp"
#include "contact/tangential_coulomb.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

namespace shearbox
{
template <class N, class D, class T, class R, class C>
struct ResolvedLaw;

struct ContactLaw
{
  using Normal = std::variant<NormalLinear>;
  using Damping = std::variant<NoDamping, ViscousDamping>;
  using Tangential = std::variant<TangentialCoulomb>;
  using Rolling = std::variant<NoRolling, RollingLinear, RollingLinearDamped>;
  using Cohesion = std::variant<NoCohesion, CapillaryBridge>;

  Normal normal;
  Damping damping;
  Tangential tangential;
  Rolling rolling;
  Cohesion cohesion = NoCohesion{};

  /// Calls f(normal, damping, tangential, rolling, cohesion) with the concrete slot laws.
  template <class F>
  decltype(auto) visit(F&& f) const
  {
    return std::visit(std::forward<F>(f), normal, damping, tangential, rolling, cohesion);
  }

  /// Calls f(law) with a ResolvedLaw: the same law with every slot's type known at compile time.
  template <class F>
  decltype(auto) resolve(F&& f) const;

  /// The law as a ResolvedLaw of the given slot types, or nothing if a slot holds another law.
  template <class N, class D, class T, class R, class C>
  [[nodiscard]] std::optional<ResolvedLaw<N, D, T, R, C>> resolved_as() const;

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

template <class N, class D, class T, class R, class C>
inline ContactResult evaluate_contact(const N& normal, const D& damping, const T& tangential,
                                      const R& rolling, const C& cohesion,
                                      const ContactGeometry& g, ContactHistory& history)
{
  constexpr bool cohesive = !std::is_same_v<C, NoCohesion>;
  ContactResult out;
  out.normal_force = normal.force(g);
  // The bridge pulls the grains together: while they touch, the contact carries its pull on top
  // of the spring force, and friction and rolling resistance are limited by that total load
  // (Scholtes et al. 2009); across a gap only the pull acts.
  double pull = 0.0;
  double load = out.normal_force;
  if constexpr (cohesive)
  {
    pull = cohesion.pull(g, history);
    load = g.overlap > 0.0 ? out.normal_force + pull : 0.0;
  }
  const double normal_speed = g.relative_velocity.dot(g.normal);
  const Vec3 tangential_velocity = g.relative_velocity - normal_speed * g.normal;
  Vec3 normal_dashpot = damping.normal(g, normal_speed);
  if constexpr (cohesive)
    if (g.overlap <= 0.0)
      normal_dashpot.setZero(); // a dashpot acts only in contact
  const bool sliding = tangential.update(g, tangential_velocity, load, history.shear_force);
  const Vec3 shear_dashpot = sliding ? Vec3::Zero() : damping.shear(g, tangential_velocity);
  const bool rolling_at_limit = rolling.update(g, load, history.rolling_moment);
  out.force = out.normal_force * g.normal + normal_dashpot + history.shear_force + shear_dashpot;
  if constexpr (cohesive)
    out.force -= pull * g.normal;
  out.moment = history.rolling_moment;
  if constexpr (R::has_dashpot)
    out.moment += rolling.dashpot(g, rolling_at_limit);
  return out;
}

/// A contact law whose slots are concrete types, so a force loop compiles for that combination.
template <class N, class D, class T, class R, class C>
struct ResolvedLaw
{
  using NormalLaw = N;
  using DampingLaw = D;
  using TangentialLaw = T;
  using RollingLaw = R;
  using CohesionLaw = C;

  const N& normal;
  const D& damping;
  const T& tangential;
  const R& rolling;
  const C& cohesion;

  /// Only dashpots use the effective mass; without them the force loops skip its division.
  static constexpr bool needs_effective_mass = !std::is_same_v<D, NoDamping>;
  /// Only a rolling dashpot uses the rolling inertia.
  static constexpr bool needs_rolling_inertia = R::has_dashpot;
  /// Only a cohesive law acts between grains that do not touch.
  static constexpr bool acts_apart = !std::is_same_v<C, NoCohesion>;

  ContactResult operator()(const ContactGeometry& g, ContactHistory& history) const
  {
    return evaluate_contact(normal, damping, tangential, rolling, cohesion, g, history);
  }

  /// See ContactLaw::interaction_range(); a compile-time zero for laws acting only in overlap.
  [[nodiscard]] double interaction_range() const
  {
    return std::max({slot_interaction_range(normal), slot_interaction_range(damping),
                     slot_interaction_range(tangential), slot_interaction_range(rolling),
                     slot_interaction_range(cohesion)});
  }
};

template <class F>
decltype(auto) ContactLaw::resolve(F&& f) const
{
  return visit(
    [&](const auto& n, const auto& d, const auto& t, const auto& r, const auto& c)
    {
      using Law = ResolvedLaw<std::decay_t<decltype(n)>, std::decay_t<decltype(d)>,
                              std::decay_t<decltype(t)>, std::decay_t<decltype(r)>,
                              std::decay_t<decltype(c)>>;
      return f(Law{n, d, t, r, c});
    });
}

template <class N, class D, class T, class R, class C>
std::optional<ResolvedLaw<N, D, T, R, C>> ContactLaw::resolved_as() const
{
  const N* n = std::get_if<N>(&normal);
  const D* d = std::get_if<D>(&damping);
  const T* t = std::get_if<T>(&tangential);
  const R* r = std::get_if<R>(&rolling);
  const C* c = std::get_if<C>(&cohesion);
  if (!n || !d || !t || !r || !c)
    return std::nullopt;
  return ResolvedLaw<N, D, T, R, C>{*n, *d, *t, *r, *c};
}

/// A law whose slots are chosen at run time, for a force loop that serves any law (one check
/// per contact). The engine uses it only where compiling a loop per law pair would not pay.
struct RuntimeLaw
{
  const ContactLaw& law;

  static constexpr bool needs_effective_mass = true;
  static constexpr bool needs_rolling_inertia = true;

  ContactResult operator()(const ContactGeometry& g, ContactHistory& history) const;
  [[nodiscard]] double interaction_range() const;
};

inline double ContactLaw::interaction_range() const
{
  return resolve([](const auto& law) { return law.interaction_range(); });
}

/// Convenience for tests and one-off evaluations: dispatches and evaluates one contact.
inline ContactResult evaluate_contact(const ContactLaw& law, const ContactGeometry& g,
                                      ContactHistory& history)
{
  return law.visit([&](const auto& n, const auto& d, const auto& t, const auto& r, const auto& c)
                   { return evaluate_contact(n, d, t, r, c, g, history); });
}

inline ContactResult RuntimeLaw::operator()(const ContactGeometry& g, ContactHistory& history) const
{
  return evaluate_contact(law, g, history);
}

inline double RuntimeLaw::interaction_range() const
{
  return law.interaction_range();
}
} // namespace shearbox
