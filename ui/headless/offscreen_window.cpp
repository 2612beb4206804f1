#include "headless/offscreen_window.hpp"

#include <vtkWindowToImageFilter.h>

namespace shearbox::headless
{
OffscreenWindow::OffscreenWindow(int width, int height)
  : context_(width, height), window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New())
{
  // VTK uses the context that is current instead of making one through GLX.
  window_->SetOwnContext(false);
  window_->SetSize(width, height);
  window_->SetMultiSamples(0); // 8x MSAA costs ~4x on llvmpipe
  window_->SetOffScreenRendering(1);
  window_->SetMapped(1);
  window_->SetIsCurrent(true);
  window_->SetReadyForRendering(true);
  window_->SetForceMaximumHardwareLineWidth(1);
  window_->InitializeFromCurrentContext();
}

vtkSmartPointer<vtkImageData> OffscreenWindow::render()
{
  context_.make_current();
  window_->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window_);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}
} // namespace shearbox::headless
