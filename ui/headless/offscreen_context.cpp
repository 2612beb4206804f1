#include "headless/offscreen_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace shearbox::headless
{
struct OffscreenContext::State
{
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0;
  int height = 0;
};

OffscreenContext::OffscreenContext(int width, int height) : state_(std::make_unique<State>())
{
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw std::runtime_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is outside 1..16384 pixels per side");
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA,
                            OSMESA_DEPTH_BITS, 24,
                            OSMESA_STENCIL_BITS, 8,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 2,
                            0};
  state_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!state_->context)
    throw std::runtime_error("OSMesa could not create an OpenGL 3.2 core context "
                             "(is libosmesa6 installed?)");
  state_->width = width;
  state_->height = height;
  state_->buffer.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  make_current();
}

OffscreenContext::~OffscreenContext()
{
  if (state_->context)
    OSMesaDestroyContext(state_->context);
}

void OffscreenContext::make_current()
{
  if (!OSMesaMakeCurrent(state_->context, state_->buffer.data(), GL_UNSIGNED_BYTE, state_->width,
                         state_->height))
    throw std::runtime_error("OSMesa could not make its context current");
}

std::string OffscreenContext::description() const
{
  using GetString = const unsigned char* (*)(unsigned int);
  auto get = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  const unsigned char* version = get ? get(0x1F02 /* GL_VERSION */) : nullptr;
  return std::string("OSMesa, OpenGL ") + (version ? reinterpret_cast<const char*>(version) : "?");
}
} // namespace shearbox::headless
