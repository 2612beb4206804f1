#pragma once
// The 3D picture of one snapshot: particles, force chains, displacement vectors, the box, a colour
// bar and a title in one vtkRenderer. The GUI puts the renderer in its window, the headless
// exporter in an off-screen one: one code path for both. It only ever reads a Snapshot.
#include "measure/snapshot.hpp"
#include "scene/box_layer.hpp"
#include "scene/displacement_layer.hpp"
#include "scene/force_chain_layer.hpp"
#include "scene/particle_layer.hpp"
#include "scene/scene_options.hpp"

#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

namespace shearbox::scene
{
class SpecimenScene
{
public:
  SpecimenScene();
  /// Rebuilds every layer from `snapshot` (cheap: a few ms for 20 000 particles).
  void show(const Snapshot& snapshot, const SceneOptions& options);
  /// Points the camera at the box from `direction`, fitting the whole specimen.
  void reset_camera(ViewDirection direction);
  /// Text size of the colour bar and legend in pixels (the title is 1.4 times larger).
  void set_font_size(int body);

  [[nodiscard]] vtkRenderer* renderer() const { return renderer_; }
  [[nodiscard]] const ParticleLayer& particles() const { return particles_; }
  [[nodiscard]] const ForceChainLayer& force_chains() const { return chains_; }
  [[nodiscard]] const DisplacementLayer& displacements() const { return displacements_; }

private:
  vtkSmartPointer<vtkRenderer> renderer_;
  ParticleLayer particles_;
  ForceChainLayer chains_;
  DisplacementLayer displacements_;
  BoxLayer box_;
  vtkSmartPointer<vtkScalarBarActor> colour_bar_;
  vtkSmartPointer<vtkTextActor> title_;
  Vec3 centre_ = Vec3::Zero();
  Vec3 size_ = Vec3::Ones();
};
} // namespace shearbox::scene
