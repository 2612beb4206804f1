#pragma once
// The cohesion slot: an attractive normal force between grains. The bridge's pull acts along the
// contact normal and adds to the load the contact carries, so the Coulomb and rolling limits grow
// with it (evaluate_contact).
#include "contact/contact_geometry.hpp"

#include <cmath>
#include <numbers>

namespace shearbox
{
/// Dry grains: no attraction.
struct NoCohesion
{
  [[nodiscard]] double pull(const ContactGeometry&, ContactHistory&) const { return 0.0; }
};

/// A pendular liquid bridge between two grains (moist sand), the closed-form approximation of
/// Willett, Adams, Johnson & Seville (2000), Langmuir 16:9396, eqs. (12)-(13) and (15):
///   F = 2 pi R gamma cos(theta) / (1 + 2.1 S + 10 S^2),   S = (s / 2) / sqrt(V / R),
/// s the gap between the surfaces (F = 2 pi R gamma cos(theta) in overlap: the pull-off force),
/// R = 2 R1 R2 / (R1 + R2) the Derjaguin radius, V the bridge volume. The engine applies it
/// between grains only: the box walls are dry. The bridge
/// forms when the grains touch and breaks at the rupture gap
///   s_c = (1 + theta / 2) (V*^(1/3) + 0.1 V*^(2/3)) R,   V* = V / R^3,
/// so a pair that separates keeps its pull until s_c and a pair that approaches feels nothing
/// until it touches (the hysteresis of real bridges). V is given as V* = V / R^3, so every bridge
/// holds the same liquid relative to its grains' size, as a uniformly wetted sand does.
class CapillaryBridge
{
public:
  CapillaryBridge() = default;
  /// gamma (N/m; water at 20 C: 0.0728), theta (rad), V* = V / R^3, and the largest sphere
  /// radius (m), which bounds the reach.
  CapillaryBridge(double gamma, double theta, double volume_ratio, double largest)
    : surface_tension_(gamma)
    , largest_radius_(largest)
    , pull_off_per_radius_(2.0 * std::numbers::pi * gamma * std::cos(theta))
    , rupture_per_radius_((1.0 + 0.5 * theta) *
                          (std::cbrt(volume_ratio) + 0.1 * std::cbrt(volume_ratio * volume_ratio)))
    , half_inv_sqrt_volume_(0.5 / std::sqrt(volume_ratio))
  {
  }

  [[nodiscard]] double surface_tension() const { return surface_tension_; }
  [[nodiscard]] double largest_radius() const { return largest_radius_; }
  /// The pull-off force per Derjaguin radius, 2 pi gamma cos(theta), N/m.
  [[nodiscard]] double pull_off_per_radius() const { return pull_off_per_radius_; }
  /// s_c / R: the rupture gap per Derjaguin radius.
  [[nodiscard]] double rupture_per_radius() const { return rupture_per_radius_; }
  /// The force of a bridge at gap s (s <= 0 in overlap) between grains of Derjaguin radius R.
  [[nodiscard]] double force_at_gap(double gap, double derjaguin_radius) const
  {
    const double f0 = pull_off_per_radius_ * derjaguin_radius;
    if (gap <= 0.0)
      return f0;
    const double s = gap * half_inv_sqrt_volume_ / derjaguin_radius;
    return f0 / (1.0 + 2.1 * s + 10.0 * s * s);
  }
  /// The gap beyond which no bridge holds: the largest pair (two spheres of the largest radius,
  /// R = largest_radius) has the longest bridge.
  [[nodiscard]] double interaction_range() const { return rupture_per_radius_ * largest_radius_; }

  /// The attraction (N, >= 0) on the pair, forming the bridge at touch and breaking it at s_c.
  double pull(const ContactGeometry& g, ContactHistory& history) const
  {
    // R_eff = R1 R2 / (R1 + R2) is half the Derjaguin radius.
    const double derjaguin_radius = 2.0 * g.effective_radius;
    const double gap = -g.overlap;
    if (gap <= 0.0)
      history.capillary_bridge = 1.0;
    else if (history.capillary_bridge == 0.0 || gap >= rupture_per_radius_ * derjaguin_radius)
    {
      history.capillary_bridge = 0.0;
      return 0.0;
    }
    return force_at_gap(gap, derjaguin_radius);
  }

private:
  double surface_tension_ = 0.0;
  double largest_radius_ = 0.0;
  // Derived once: the force loop calls pull() for every pair in reach at every step.
  double pull_off_per_radius_ = 0.0;
  double rupture_per_radius_ = 0.0;
  double half_inv_sqrt_volume_ = 0.0; ///< 1 / (2 sqrt(V*)): S = s / (2 R sqrt(V*))
};
} // namespace shearbox
