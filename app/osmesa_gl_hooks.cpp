// GL lookup hooks that let Debian's GLX-only VTK render into an OSMesa context with no display.
// They must live in the executable and be exported (ENABLE_EXPORTS) so that they win over libGL's:
//  - GLEW asks glXGetProcAddress(ARB) for every GL entry point; answer from OSMesa instead.
//  - glewInit ends with glxewInit, which fails with "no GLX display" (GLEW error 4) although every
//    GL entry point was found; that error alone is harmless here, so report success.
#include <GL/osmesa.h>
#include <dlfcn.h>

namespace
{
using GlProcedure = void (*)();
constexpr unsigned int glew_ok = 0;
constexpr unsigned int glew_error_no_glx_display = 4;
} // namespace

extern "C"
{
__attribute__((visibility("default"))) GlProcedure glXGetProcAddress(const unsigned char* name)
{
  return reinterpret_cast<GlProcedure>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

__attribute__((visibility("default"))) GlProcedure glXGetProcAddressARB(const unsigned char* name)
{
  return glXGetProcAddress(name);
}

__attribute__((visibility("default"))) unsigned int glewInit()
{
  using GlewInit = unsigned int (*)();
  static const auto real = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real)
    return 1; // GLEW_ERROR_NO_GL_VERSION: VTK then reports that OpenGL is unusable
  const unsigned int result = real();
  return result == glew_error_no_glx_display ? glew_ok : result;
}
}
