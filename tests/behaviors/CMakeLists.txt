coop_add_test(behaviors_tests
  SOURCES red_blob_test.cpp box_math_test.cpp params_test.cpp controller_docking_test.cpp
          controller_push_test.cpp controller_search_test.cpp controller_vote_test.cpp
          controller_fallback_test.cpp controller_eye_test.cpp
  LIBS coop::behaviors coop::platform_mock)
coop_robot_side(behaviors_tests)

# The robot's compiler is GCC 4.9 (C++14): a syntax check with the armhf cross compiler, if present.
find_program(COOP_ARM_CXX arm-linux-gnueabihf-g++)
if(COOP_ARM_CXX)
  file(GLOB arm_sources ${PROJECT_SOURCE_DIR}/behaviors/src/*.cpp ${PROJECT_SOURCE_DIR}/platform/mock/src/*.cpp)
  add_test(NAME behaviors_arm_cxx14_syntax
           COMMAND ${COOP_ARM_CXX} -std=c++14 -Wall -Wextra -Wpedantic -Werror -fsyntax-only
                   -I${PROJECT_SOURCE_DIR}/behaviors/include -I${PROJECT_SOURCE_DIR}/platform/include
                   -I${PROJECT_SOURCE_DIR}/platform/mock/include ${arm_sources})
endif()
