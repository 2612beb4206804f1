#include "scene/specimen_scene.hpp"

#include "scene/specimen_bounds.hpp"

#include <vtkCamera.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

namespace shearbox::scene
{
SpecimenScene::SpecimenScene()
  : renderer_(vtkSmartPointer<vtkRenderer>::New()), colour_bar_(vtkSmartPointer<vtkScalarBarActor>::New()),
    title_(vtkSmartPointer<vtkTextActor>::New())
{
  renderer_->SetBackground(1.0, 1.0, 1.0);
  renderer_->AddActor(particles_.actor());
  for (const auto& line : chains_.line_actors())
    renderer_->AddActor(line);
  renderer_->AddActor(chains_.bridge_actor());
  renderer_->AddActor(chains_.bridge_line_actor());
  renderer_->AddActor(chains_.legend_actor());
  renderer_->AddActor2D(chains_.legend_text());
  renderer_->AddActor(displacements_.actor());
  renderer_->AddActor2D(displacements_.legend_text());
  renderer_->AddActor(box_.outline());
  renderer_->AddActor(box_.panels());
  renderer_->AddActor(chains_.actor());

  // Horizontal, under the box on the right; the force-chain legend sits under it on the left.
  colour_bar_->SetOrientationToHorizontal();
  colour_bar_->SetNumberOfLabels(2); // the ends; the title sits between them
  colour_bar_->SetLabelFormat("%.4g"); // 140.1 N reads 140.1, not "140."
  colour_bar_->SetBarRatio(0.3);
  colour_bar_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  // Labels and title above the bar: below it (PrecedeScalarBar) VTK 9.1 draws the labels over
  // the bar's ends when the font is larger than its layout expects.
  colour_bar_->SetTextPositionToSucceedScalarBar();
  colour_bar_->SetVerticalTitleSeparation(6);
  colour_bar_->GetPositionCoordinate()->SetValue(0.46, 0.03); // room for the end label's half
  colour_bar_->SetWidth(0.42);
  colour_bar_->SetHeight(0.13);
  colour_bar_->UnconstrainedFontSizeOn();
  for (auto* text : {colour_bar_->GetTitleTextProperty(), colour_bar_->GetLabelTextProperty()})
  {
    text->SetColor(0.1, 0.1, 0.1);
    text->ItalicOff();
    text->BoldOff();
    text->ShadowOff();
  }
  colour_bar_->SetVisibility(false); // until show() gives it a colour map
  renderer_->AddActor2D(colour_bar_);

  title_->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  title_->GetTextProperty()->SetJustificationToCentered();
  title_->GetTextProperty()->SetVerticalJustificationToTop();
  title_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title_->GetPositionCoordinate()->SetValue(0.5, 0.97);
  renderer_->AddActor2D(title_);
  set_font_size(16);
}

void SpecimenScene::set_font_size(int body)
{
  colour_bar_->GetTitleTextProperty()->SetFontSize(body);
  colour_bar_->GetLabelTextProperty()->SetFontSize(body);
  title_->GetTextProperty()->SetFontSize(body * 7 / 5);
  chains_.legend_text()->GetTextProperty()->SetFontSize(body);
  displacements_.legend_text()->GetTextProperty()->SetFontSize(body);
}

void SpecimenScene::show(const Snapshot& snapshot, const SceneOptions& options)
{
  particles_.update(snapshot, options);
  chains_.update(snapshot, options);
  displacements_.update(snapshot, options);
  box_.update(snapshot, options);

  // The colour bar explains the most prominent layer.
  vtkScalarsToColors* colours = nullptr;
  std::string bar_title;
  if (options.force_chains)
  {
    colours = chains_.colour_map();
    bar_title = "normal force (N)";
  }
  else if (options.displacement_vectors)
  {
    colours = displacements_.colour_map();
    bar_title = "vertical displacement (mm)";
  }
  else if (options.particles)
  {
    colours = particles_.colour_map();
    bar_title = info(options.colour_by).title;
  }
  colour_bar_->SetVisibility(options.colour_bar && colours != nullptr);
  if (colours)
  {
    colour_bar_->SetLookupTable(colours);
    colour_bar_->SetTitle(bar_title.c_str());
  }
  title_->SetInput(options.title.c_str());
  title_->SetVisibility(!options.title.empty());

  if (const SpecimenBounds b = specimen_bounds(snapshot); b.valid())
  {
    centre_ = 0.5 * (b.low + b.high);
    size_ = (b.high - b.low).cwiseMax(Vec3::Constant(1e-9));
  }
}

void SpecimenScene::reset_camera(ViewDirection direction)
{
  auto* camera = renderer_->GetActiveCamera();
  const double span = size_.norm();
  camera->SetViewUp(0, 0, 1);
  if (direction == ViewDirection::Front)
  {
    // Fit the box, with room below it for the legend and the colour bar.
    renderer_->ComputeAspect(); // GetAspect() is otherwise only updated while rendering
    double aspect[2] = {1.0, 1.0};
    renderer_->GetAspect(aspect);
    const double half_height = 0.5 * size_.z() * 1.7;
    const double half_width = 0.5 * size_.x() * 1.15;
    const Vec3 focus = centre_ - Vec3(0, 0, 0.12 * size_.z());
    const Vec3 eye = focus - Vec3(0, 3.0 * span, 0);
    camera->SetFocalPoint(focus.data());
    camera->SetPosition(eye.data());
    camera->ParallelProjectionOn();
    camera->SetParallelScale(std::max(half_height, half_width / std::max(aspect[0], 1e-6)));
  }
  else
  {
    const Vec3 eye = centre_ + span * Vec3(-1.1, -1.9, 1.0);
    camera->SetFocalPoint(centre_.data());
    camera->SetPosition(eye.data());
    camera->ParallelProjectionOff();
    camera->SetViewAngle(30.0);
  }
  renderer_->ResetCameraClippingRange();
}
} // namespace shearbox::scene
