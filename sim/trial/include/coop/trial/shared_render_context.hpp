// The GL context trials draw with, made by the process that runs them and lent to each trial.
#pragma once

#include <memory>

#include "coop/sim/render/render_context.hpp"

namespace coop::trial {

/// A process's OSMesa context, created the first time a trial draws something: creation
/// compiles shaders (tens of ms), so trials share it, and trials that draw nothing (projected
/// sensing, no media) never pay for it. Owned by the caller (a tool's main, a test fixture);
/// it must outlive every trial it is lent to. One thread at a time.
class SharedRenderContext {
 public:
  SharedRenderContext() = default;
  SharedRenderContext(const SharedRenderContext&) = delete;
  SharedRenderContext& operator=(const SharedRenderContext&) = delete;

  sim::render::RenderContext& get() {
    if (!context_) context_ = std::make_unique<sim::render::RenderContext>();
    return *context_;
  }
  bool created() const { return context_ != nullptr; }

 private:
  std::unique_ptr<sim::render::RenderContext> context_;
};

}  // namespace coop::trial
