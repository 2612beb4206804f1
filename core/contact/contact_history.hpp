#pragma once
// What a contact carries from one step to the next, one group of fields per slot of the contact
// law. A new law that keeps state adds its field here and a row to contact_history_fields(); the
// contact store then reorders, saves and loads it with the rest.
#include "model/vec3.hpp"

#include <array>
#include <variant>

namespace shearbox
{
/// State carried by a contact from one step to the next, on the contact's first body (the owner
/// of a pair, or the sphere at a wall). Zero for a new contact and for a contact that is apart.
struct ContactHistory
{
  Vec3 shear_force = Vec3::Zero();    ///< N, tangential slot: incremental linear shear spring
  Vec3 rolling_moment = Vec3::Zero(); ///< N m, rolling slot: incremental rolling spring
  double capillary_bridge = 0.0;      ///< cohesion slot: 1 while a liquid bridge holds the pair

  [[nodiscard]] bool is_zero() const
  {
    return shear_force.isZero(0.0) && rolling_moment.isZero(0.0) && capillary_bridge == 0.0;
  }
};

/// One field of ContactHistory, for the code that must visit every field (reorder, save, load).
struct ContactHistoryField
{
  const char* name;
  const char* unit;
  std::variant<Vec3 ContactHistory::*, double ContactHistory::*> member;
  /// A vector acting on the first body changes sign when the roles of the two bodies swap (the
  /// second body feels the opposite force and moment).
  bool flips_with_roles;
  /// A field added after files were first written: a file without it reads as zero.
  bool absent_reads_as_zero = false;
};

inline const std::array<ContactHistoryField, 3>& contact_history_fields()
{
  static const std::array<ContactHistoryField, 3> fields{{
    {"shear_force", "N", &ContactHistory::shear_force, true},
    {"rolling_moment", "N m", &ContactHistory::rolling_moment, true},
    {"capillary_bridge", "-", &ContactHistory::capillary_bridge, false, true},
  }};
  return fields;
}

/// The history as the other body of the pair sees it.
inline ContactHistory with_roles_swapped(ContactHistory h)
{
  for (const ContactHistoryField& f : contact_history_fields())
    if (f.flips_with_roles)
      std::visit([&](auto member) { h.*member = -(h.*member); }, f.member);
  return h;
}
} // namespace shearbox
