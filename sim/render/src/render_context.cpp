#include <cstddef>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "gl.hpp"

namespace coop::sim::render {
namespace {

// Per-vertex Lambert shading with one light from above plus ambient. The diffuse gain makes an
// upward face exactly its own colour, so a colour in the scenario is what the camera sees on a
// top face (and flat floor decals keep their colour); side faces are darker.
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_mvp;
uniform mat3 u_rot;
uniform vec3 u_light;
uniform float u_ambient;
uniform float u_diffuse;
out vec3 v_colour;
void main() {
  float lambert = max(dot(u_rot * a_normal, u_light), 0.0);
  v_colour = a_colour.rgb * clamp(u_ambient + u_diffuse * lambert, 0.0, 1.0);
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_colour;
out vec4 frag;
void main() { frag = vec4(v_colour, 1.0); }
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

GLuint link_program() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("render: shader program failed to link");
  return program;
}

// Mesa reads LP_NUM_THREADS once, when the process's first context is created.
void set_rasterizer_threads(int threads) {
  if (threads < 0) return;  // the environment's value, or Mesa's default (one per core)
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
}

}  // namespace

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COOP_RENDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(COOP_RENDER_ASAN)
// Mesa keeps a few hundred bytes per process for the framebuffer it attaches in
// OSMesaMakeCurrent and never frees them, even after OSMesaDestroyContext. Not ours to fix:
// without this every ASan test that renders would fail at exit.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
#endif

void RenderContext::Impl::make_current() {
  if (OSMesaGetCurrentContext() == ctx) return;
  if (!OSMesaMakeCurrent(ctx, dummy.data(), GL_UNSIGNED_BYTE, 4, 4))
    throw std::runtime_error("render: OSMesaMakeCurrent failed");
}

RenderContext::RenderContext(const RenderContextOptions& options) : impl_(new Impl) {
  set_rasterizer_threads(options.rasterizer_threads);
  load_gl();
  // Compatibility profile 4.5 (llvmpipe); the program below uses only core features.
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("render: OSMesaCreateContextExt failed");
  impl_->dummy.assign(4 * 4 * 4, 0);
  impl_->make_current();
  // Top row first for the default buffer; the cameras' FBOs get the same order from a y-flipped
  // projection (glReadPixels of an FBO always starts at GL's bottom row).
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  impl_->program = link_program();
  Impl& m = *impl_;
  m.u_mvp = glGetUniformLocation(m.program, "u_mvp");
  m.u_rot = glGetUniformLocation(m.program, "u_rot");
  m.u_light = glGetUniformLocation(m.program, "u_light");
  m.u_ambient = glGetUniformLocation(m.program, "u_ambient");
  m.u_diffuse = glGetUniformLocation(m.program, "u_diffuse");
  glUseProgram(m.program);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  // Every solid is closed (or seen from one side only) and wound counter-clockwise from outside;
  // culling back faces skips the hidden outer faces of the room and arena walls (most of the
  // overhead frame's fragments before). The projection keeps
  // OpenCV's y down, which mirrors window space, so front faces appear clockwise.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CW);
  glDisable(GL_DITHER);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
}

RenderContext::~RenderContext() {
  if (impl_->ctx != nullptr) {
    impl_->make_current();
    glDeleteProgram(impl_->program);
    OSMesaDestroyContext(impl_->ctx);
  }
}

void RenderContext::make_current() {
  impl_->make_current();
}

std::string RenderContext::renderer_name() const {
  impl_->make_current();
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return name != nullptr ? name : "";
}

Mesh::Mesh(const std::vector<Vertex>& vertices) : count_(static_cast<GLsizei>(vertices.size())) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  glEnableVertexAttribArray(kAttribPosition);
  glVertexAttribPointer(kAttribPosition, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, p)));
  glEnableVertexAttribArray(kAttribNormal);
  glVertexAttribPointer(kAttribNormal, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, n)));
  glEnableVertexAttribArray(kAttribColour);
  glVertexAttribPointer(kAttribColour, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, c)));
  glBindVertexArray(0);
}

Mesh::~Mesh() {
  release();
}

Mesh::Mesh(Mesh&& o) noexcept : vao_(o.vao_), vbo_(o.vbo_), count_(o.count_) {
  o.vao_ = o.vbo_ = 0;
  o.count_ = 0;
}

Mesh& Mesh::operator=(Mesh&& o) noexcept {
  if (this != &o) {
    release();
    std::swap(vao_, o.vao_);
    std::swap(vbo_, o.vbo_);
    std::swap(count_, o.count_);
  }
  return *this;
}

void Mesh::release() {
  if (vbo_ != 0) glDeleteBuffers(1, &vbo_);
  if (vao_ != 0) glDeleteVertexArrays(1, &vao_);
  vao_ = vbo_ = 0;
  count_ = 0;
}

void Mesh::draw() const {
  if (count_ == 0) return;
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, count_);
}

RenderTarget::RenderTarget(int width_px, int height_px) : w_(width_px), h_(height_px) {
  glGenRenderbuffers(1, &colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w_, h_);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: incomplete framebuffer " + std::to_string(w_) + "x" +
                             std::to_string(h_));
}

RenderTarget::~RenderTarget() {
  release();
}

RenderTarget::RenderTarget(RenderTarget&& o) noexcept
    : fbo_(o.fbo_), colour_(o.colour_), depth_(o.depth_), w_(o.w_), h_(o.h_) {
  o.fbo_ = o.colour_ = o.depth_ = 0;
}

RenderTarget& RenderTarget::operator=(RenderTarget&& o) noexcept {
  if (this != &o) {
    release();
    std::swap(fbo_, o.fbo_);
    std::swap(colour_, o.colour_);
    std::swap(depth_, o.depth_);
    std::swap(w_, o.w_);
    std::swap(h_, o.h_);
  }
  return *this;
}

void RenderTarget::release() {
  if (fbo_ != 0) glDeleteFramebuffers(1, &fbo_);
  if (colour_ != 0) glDeleteRenderbuffers(1, &colour_);
  if (depth_ != 0) glDeleteRenderbuffers(1, &depth_);
  fbo_ = colour_ = depth_ = 0;
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w_, h_);
}

void RenderTarget::read_rgba(std::uint8_t* out) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, out);
}

void RenderTarget::read_rgba_rect(int x, int y, int w, int h, std::uint8_t* image,
                                  int image_width_px) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ROW_LENGTH, image_width_px);
  const std::size_t first = 4 * (static_cast<std::size_t>(y) * image_width_px + x);
  glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image + first);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
}

}  // namespace coop::sim::render
