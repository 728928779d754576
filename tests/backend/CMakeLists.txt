# The one backend test suite (backend_suite.hpp), run on every backend: the robot-side ones
# (MockRobot, KheperaRobot on the libkhepera test double; C++14, also under qemu-arm) and the
# simulated one (SimRobot; host only).
if(TARGET coop_platform_khepera AND TARGET coop_fake_libkhepera AND TARGET coop_platform_mock)
  coop_add_test(backend_robot_side_tests SOURCES robot_backends_test.cpp
                LIBS coop::platform_khepera coop_fake_libkhepera coop::platform_mock)
  coop_robot_side(backend_robot_side_tests)
endif()
if(TARGET coop_platform_sim)
  coop_add_test(backend_sim_tests SOURCES sim_backend_test.cpp
                LIBS coop::platform_sim coop::scenario coop::world)
endif()
