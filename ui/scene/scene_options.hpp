#pragma once
// What a specimen scene shows and how: one plain struct that the GUI's controls and the
// `shearbox figure` options both fill in, so a picture on screen and an exported one agree.
#include "scene/particle_quantity.hpp"

#include <memory>
#include <optional>
#include <string>

namespace shearbox::scene
{
enum class ViewDirection
{
  Front, ///< orthographic, looking along +y: x to the right, z up (the paper's viewpoint)
  Iso    ///< perspective from the front-left-top
};

/// Parses "front" or "iso"; throws std::invalid_argument otherwise.
ViewDirection parse_view_direction(const std::string& name);

struct Slab
{
  double y_min = 0.0; ///< m
  double y_max = 0.0; ///< m
};

struct SceneOptions
{
  bool particles = true;
  ParticleQuantity colour_by = ParticleQuantity::Radius;
  bool fixed_colour_range = false;  ///< use colour_min/colour_max instead of the data range
  double colour_min = 0.0;          ///< display unit of colour_by
  double colour_max = 1.0;
  double particle_opacity = 1.0;

  bool force_chains = false;
  /// N: the force drawn at full chain width, the same for every picture that must compare;
  /// 0 = the largest normal force of the snapshot.
  double force_scale = 0.0;
  double force_threshold = 0.0;     ///< N, weaker contacts are not drawn
  /// m: width of a chain carrying force_scale; 0 = the mean particle radius.
  double chain_width = 0.0;
  /// Draw chains as flat lines, their pixel width in 6 classes of force, instead of cylinders
  /// (on llvmpipe wide lines cost about as much as cylinder imposters; a matter of taste).
  bool chains_as_lines = false;

  bool displacement_vectors = false;
  double displacement_scale = 1.0;  ///< arrow length / particle displacement
  /// Arrows start at the particle positions of this snapshot (same particles) instead of at the
  /// start of shear; null = start of shear.
  std::shared_ptr<const Snapshot> displacement_reference;

  bool walls = true;
  std::optional<Slab> slab;         ///< only what lies in y_min <= y <= y_max
  bool colour_bar = true;
  bool legend = true;               ///< force-chain width legend
  std::string title;
  /// A lighter drawing for while the view is dragged: chains and bridges as lines whatever
  /// chains_as_lines says. (Drawing fewer particles or only the strong chains was measured and
  /// gains nothing on llvmpipe: the cost is in the pixels of the visible surface.)
  bool light = false;
};
} // namespace shearbox::scene
