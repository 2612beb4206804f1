#include "scene/scene_options.hpp"

#include <stdexcept>

namespace shearbox::scene
{
ViewDirection parse_view_direction(const std::string& name)
{
  if (name == "front")
    return ViewDirection::Front;
  if (name == "iso")
    return ViewDirection::Iso;
  throw std::invalid_argument("unknown view '" + name + "' (allowed: front, iso)");
}
} // namespace shearbox::scene
