// Whole closed-loop trials render thousands of 1920×1080 frames: minutes under ASan, so the
// tests of this folder that run them skip there (COOP_TEST_UNDER_SANITIZERS, CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>

#ifdef COOP_TEST_UNDER_SANITIZERS
#define SKIP_UNDER_SANITIZERS() \
  GTEST_SKIP() << "a whole closed-loop trial is too slow under sanitizers"
#else
#define SKIP_UNDER_SANITIZERS() (void)0
#endif
