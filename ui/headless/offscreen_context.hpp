#pragma once
// An OpenGL context with no display at all (DISPLAY unset, no X server, no GPU): Mesa's OSMesa
// renders into a buffer in memory. Debian's VTK is built for GLX only, so shearbox makes the
// context itself and lets VTK render into it through vtkGenericOpenGLRenderWindow.
// The executable must also export the GL lookup hooks in app/osmesa_gl_hooks.cpp.
#include <memory>
#include <string>

namespace shearbox::headless
{
class OffscreenContext
{
public:
  /// Creates a desktop OpenGL 3.2 core context of `width` x `height` pixels and makes it current.
  /// Throws std::runtime_error saying why when no context can be made.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current();
  [[nodiscard]] std::string description() const; ///< e.g. "OSMesa, OpenGL 4.5 (Core Profile) Mesa 22.3.6"

private:
  struct State;
  std::unique_ptr<State> state_;
};
} // namespace shearbox::headless
