// The headless OpenGL context (OSMesa, llvmpipe) every camera renders with.
#pragma once

#include <memory>
#include <string>

namespace coop::sim::render {

struct RenderContextOptions {
  /// llvmpipe rasterizer threads (LP_NUM_THREADS). Process-wide and read by Mesa once, when the
  /// first context of the process is created. -1: keep the environment's LP_NUM_THREADS, or
  /// Mesa's default (one thread per core). The default suits the trial mix (an overhead frame
  /// and two eyes per period): same total CPU as 0 threads, less wall time (docs/cameras.md).
  /// 0 renders on the calling thread: best for processes that draw only robot eyes.
  int rasterizer_threads = -1;
};

/// One OSMesa context. Create one per process (creation costs tens of milliseconds: shader
/// compilation) and pass it to every SceneRenderer; it is owned by the caller, not a singleton.
/// Each camera renders into its own framebuffer object inside this context, so switching cameras
/// never resizes a buffer. Use it from one thread at a time; every render call makes it current.
class RenderContext {
 public:
  explicit RenderContext(const RenderContextOptions& options = {});
  ~RenderContext();
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  /// Makes the context current on the calling thread.
  void make_current();
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer_name() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace coop::sim::render
