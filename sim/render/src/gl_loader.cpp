#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#define COOP_GL_LOADER 1
#include "gl.hpp"

namespace coop::sim::render {

GlApi gl_api;

namespace {

// The runtime name of Debian's libosmesa6 (Mesa 22): the development symlink libOSMesa.so is
// only in libosmesa6-dev.
constexpr const char* kOsmesaLibrary = "libOSMesa.so.8";

void load_once() {
  const char* chosen = std::getenv("COOP_OSMESA_LIBRARY");
  const std::string name = chosen != nullptr && *chosen != '\0' ? chosen : kOsmesaLibrary;
  // Never closed: Mesa keeps its allocations until exit.
  void* lib = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("render: cannot load " + name +
                             " (OSMesa, needed to render frames; Debian package libosmesa6): " +
                             (why != nullptr ? why : "unknown error"));
  }
  GlApi api;
#define COOP_GL_RESOLVE(fn)                                     \
  api.fn = reinterpret_cast<decltype(api.fn)>(dlsym(lib, #fn)); \
  if (api.fn == nullptr)                                        \
    throw std::runtime_error("render: " + name + " has no " #fn " (not an OSMesa with GL 3.3)");
  COOP_GL_FUNCTIONS(COOP_GL_RESOLVE)
#undef COOP_GL_RESOLVE
  gl_api = api;
}

}  // namespace

void load_gl() {
  // A failed load throws out of call_once, which then lets the next caller try again.
  static std::once_flag once;
  std::call_once(once, load_once);
}

}  // namespace coop::sim::render
