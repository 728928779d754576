// Internal: the GL entry points and the few GL objects the renderer uses.
//
// The entry points are not linked: libOSMesa (and through it libLLVM, ~50 MB resident and
// ~40 ms of start-up) is loaded with dlopen by the first RenderContext, so a process that never
// renders (projected mode, `coop summarize`) never maps it. The headers only declare the
// functions; each name below is a macro for a pointer in gl_api, filled by load_gl(). A GL call
// missing from the list fails to link (no library defines it), so it cannot be forgotten.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <vector>

#include "coop/sim/render/render_context.hpp"

// Every OSMesa and GL function the renderer calls.
#define COOP_GL_FUNCTIONS(X)   \
  X(OSMesaCreateContextExt)    \
  X(OSMesaDestroyContext)      \
  X(OSMesaGetCurrentContext)   \
  X(OSMesaMakeCurrent)         \
  X(OSMesaPixelStore)          \
  X(glAttachShader)            \
  X(glBindBuffer)              \
  X(glBindFramebuffer)         \
  X(glBindRenderbuffer)        \
  X(glBindVertexArray)         \
  X(glBufferData)              \
  X(glCheckFramebufferStatus)  \
  X(glClear)                   \
  X(glClearColor)              \
  X(glCompileShader)           \
  X(glCreateProgram)           \
  X(glCreateShader)            \
  X(glCullFace)                \
  X(glDeleteBuffers)           \
  X(glDeleteFramebuffers)      \
  X(glDeleteProgram)           \
  X(glDeleteRenderbuffers)     \
  X(glDeleteShader)            \
  X(glDeleteVertexArrays)      \
  X(glDepthFunc)               \
  X(glDisable)                 \
  X(glDrawArrays)              \
  X(glEnable)                  \
  X(glEnableVertexAttribArray) \
  X(glFramebufferRenderbuffer) \
  X(glFrontFace)               \
  X(glGenBuffers)              \
  X(glGenFramebuffers)         \
  X(glGenRenderbuffers)        \
  X(glGenVertexArrays)         \
  X(glGetProgramiv)            \
  X(glGetShaderInfoLog)        \
  X(glGetShaderiv)             \
  X(glGetString)               \
  X(glGetUniformLocation)      \
  X(glLinkProgram)             \
  X(glPixelStorei)             \
  X(glPolygonOffset)           \
  X(glReadPixels)              \
  X(glRenderbufferStorage)     \
  X(glScissor)                 \
  X(glShaderSource)            \
  X(glUniform1f)               \
  X(glUniform3fv)              \
  X(glUniformMatrix3fv)        \
  X(glUniformMatrix4fv)        \
  X(glUseProgram)              \
  X(glVertexAttribPointer)     \
  X(glViewport)

namespace coop::sim::render {

/// Pointers to the functions above, null until load_gl().
struct GlApi {
#define COOP_GL_POINTER(name) decltype(&::name) name = nullptr;
  COOP_GL_FUNCTIONS(COOP_GL_POINTER)
#undef COOP_GL_POINTER
};
extern GlApi gl_api;

/// Loads libOSMesa (once per process; $COOP_OSMESA_LIBRARY names another file) and fills
/// gl_api. Throws std::runtime_error naming the library or the missing function.
void load_gl();

}  // namespace coop::sim::render

// The loader itself needs the plain names.
#ifndef COOP_GL_LOADER
#define OSMesaCreateContextExt (::coop::sim::render::gl_api.OSMesaCreateContextExt)
#define OSMesaDestroyContext (::coop::sim::render::gl_api.OSMesaDestroyContext)
#define OSMesaGetCurrentContext (::coop::sim::render::gl_api.OSMesaGetCurrentContext)
#define OSMesaMakeCurrent (::coop::sim::render::gl_api.OSMesaMakeCurrent)
#define OSMesaPixelStore (::coop::sim::render::gl_api.OSMesaPixelStore)
#define glAttachShader (::coop::sim::render::gl_api.glAttachShader)
#define glBindBuffer (::coop::sim::render::gl_api.glBindBuffer)
#define glBindFramebuffer (::coop::sim::render::gl_api.glBindFramebuffer)
#define glBindRenderbuffer (::coop::sim::render::gl_api.glBindRenderbuffer)
#define glBindVertexArray (::coop::sim::render::gl_api.glBindVertexArray)
#define glBufferData (::coop::sim::render::gl_api.glBufferData)
#define glCheckFramebufferStatus (::coop::sim::render::gl_api.glCheckFramebufferStatus)
#define glClear (::coop::sim::render::gl_api.glClear)
#define glClearColor (::coop::sim::render::gl_api.glClearColor)
#define glCompileShader (::coop::sim::render::gl_api.glCompileShader)
#define glCreateProgram (::coop::sim::render::gl_api.glCreateProgram)
#define glCreateShader (::coop::sim::render::gl_api.glCreateShader)
#define glCullFace (::coop::sim::render::gl_api.glCullFace)
#define glDeleteBuffers (::coop::sim::render::gl_api.glDeleteBuffers)
#define glDeleteFramebuffers (::coop::sim::render::gl_api.glDeleteFramebuffers)
#define glDeleteProgram (::coop::sim::render::gl_api.glDeleteProgram)
#define glDeleteRenderbuffers (::coop::sim::render::gl_api.glDeleteRenderbuffers)
#define glDeleteShader (::coop::sim::render::gl_api.glDeleteShader)
#define glDeleteVertexArrays (::coop::sim::render::gl_api.glDeleteVertexArrays)
#define glDepthFunc (::coop::sim::render::gl_api.glDepthFunc)
#define glDisable (::coop::sim::render::gl_api.glDisable)
#define glDrawArrays (::coop::sim::render::gl_api.glDrawArrays)
#define glEnable (::coop::sim::render::gl_api.glEnable)
#define glEnableVertexAttribArray (::coop::sim::render::gl_api.glEnableVertexAttribArray)
#define glFramebufferRenderbuffer (::coop::sim::render::gl_api.glFramebufferRenderbuffer)
#define glFrontFace (::coop::sim::render::gl_api.glFrontFace)
#define glGenBuffers (::coop::sim::render::gl_api.glGenBuffers)
#define glGenFramebuffers (::coop::sim::render::gl_api.glGenFramebuffers)
#define glGenRenderbuffers (::coop::sim::render::gl_api.glGenRenderbuffers)
#define glGenVertexArrays (::coop::sim::render::gl_api.glGenVertexArrays)
#define glGetProgramiv (::coop::sim::render::gl_api.glGetProgramiv)
#define glGetShaderInfoLog (::coop::sim::render::gl_api.glGetShaderInfoLog)
#define glGetShaderiv (::coop::sim::render::gl_api.glGetShaderiv)
#define glGetString (::coop::sim::render::gl_api.glGetString)
#define glGetUniformLocation (::coop::sim::render::gl_api.glGetUniformLocation)
#define glLinkProgram (::coop::sim::render::gl_api.glLinkProgram)
#define glPixelStorei (::coop::sim::render::gl_api.glPixelStorei)
#define glPolygonOffset (::coop::sim::render::gl_api.glPolygonOffset)
#define glReadPixels (::coop::sim::render::gl_api.glReadPixels)
#define glRenderbufferStorage (::coop::sim::render::gl_api.glRenderbufferStorage)
#define glScissor (::coop::sim::render::gl_api.glScissor)
#define glShaderSource (::coop::sim::render::gl_api.glShaderSource)
#define glUniform1f (::coop::sim::render::gl_api.glUniform1f)
#define glUniform3fv (::coop::sim::render::gl_api.glUniform3fv)
#define glUniformMatrix3fv (::coop::sim::render::gl_api.glUniformMatrix3fv)
#define glUniformMatrix4fv (::coop::sim::render::gl_api.glUniformMatrix4fv)
#define glUseProgram (::coop::sim::render::gl_api.glUseProgram)
#define glVertexAttribPointer (::coop::sim::render::gl_api.glVertexAttribPointer)
#define glViewport (::coop::sim::render::gl_api.glViewport)
#endif

namespace coop::sim::render {

/// One vertex: position (metres, object frame), normal (object frame), colour (RGBA8).
struct Vertex {
  float p[3];
  float n[3];
  std::uint8_t c[4];
};

/// A triangle list on the GPU.
class Mesh {
 public:
  Mesh() = default;
  explicit Mesh(const std::vector<Vertex>& vertices);
  ~Mesh();
  Mesh(Mesh&& other) noexcept;
  Mesh& operator=(Mesh&& other) noexcept;
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  void draw() const;
  bool empty() const { return count_ == 0; }

 private:
  void release();
  GLuint vao_ = 0, vbo_ = 0;
  GLsizei count_ = 0;
};

/// A colour + depth framebuffer object of one camera's size.
class RenderTarget {
 public:
  RenderTarget() = default;
  RenderTarget(int width_px, int height_px);
  ~RenderTarget();
  RenderTarget(RenderTarget&& other) noexcept;
  RenderTarget& operator=(RenderTarget&& other) noexcept;
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  void bind() const;
  /// RGBA8, rows in the order drawn (the renderer flips y in its projection so row 0 is the top).
  void read_rgba(std::uint8_t* out) const;
  /// Only the pixels x..x+w−1 of rows y..y+h−1, written into a whole image of `image_width_px`
  /// RGBA8 pixels per row (rows as read_rgba).
  void read_rgba_rect(int x, int y, int w, int h, std::uint8_t* image, int image_width_px) const;
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  void release();
  GLuint fbo_ = 0, colour_ = 0, depth_ = 0;
  int w_ = 0, h_ = 0;
};

struct RenderContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> dummy;  ///< the (unused) default framebuffer, 4×4
  GLuint program = 0;
  GLint u_mvp = -1, u_rot = -1, u_light = -1, u_ambient = -1, u_diffuse = -1;
  void make_current();
};

/// Attribute locations in the renderer's one program.
constexpr GLuint kAttribPosition = 0, kAttribNormal = 1, kAttribColour = 2;

}  // namespace coop::sim::render
