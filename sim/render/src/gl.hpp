// Internal: the GL entry points (all from libOSMesa) and the few GL objects the renderer uses.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <vector>

#include "coop/sim/render/render_context.hpp"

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
