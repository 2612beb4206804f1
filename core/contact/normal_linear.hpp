#pragma once
#include "contact/contact_geometry.hpp"

namespace shearbox
{
/// Linear normal spring without tension: F_n = k_n * overlap (PFC linear model, F^l normal part).
struct NormalLinear
{
  [[nodiscard]] double force(const ContactGeometry& g) const
  {
    return g.overlap > 0.0 ? g.normal_stiffness * g.overlap : 0.0;
  }
};
} // namespace shearbox
