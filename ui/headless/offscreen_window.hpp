#pragma once
// A VTK render window drawing into an OffscreenContext: add renderers, render, read the pixels.
#include "headless/offscreen_context.hpp"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <filesystem>

namespace shearbox::headless
{
class OffscreenWindow
{
public:
  OffscreenWindow(int width, int height);
  [[nodiscard]] vtkGenericOpenGLRenderWindow* window() const { return window_; }
  /// Renders every renderer and returns the picture (RGB, origin at the bottom left).
  vtkSmartPointer<vtkImageData> render();
  [[nodiscard]] std::string description() const { return context_.description(); }

private:
  OffscreenContext context_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
};
} // namespace shearbox::headless
