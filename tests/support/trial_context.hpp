// The GL context a test process lends to its trials: one per process, as the tools keep one.
#pragma once

#include "coop/trial/shared_render_context.hpp"

namespace coop::test_support {

inline trial::SharedRenderContext& trial_render_context() {
  static trial::SharedRenderContext context;
  return context;
}

}  // namespace coop::test_support
