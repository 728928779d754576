# Khepera IV backend on the libkhepera test double (the double itself is added by
# platform/khepera when no real libkhepera is given).
if(NOT TARGET coop_platform_khepera OR NOT TARGET coop_fake_libkhepera)
  return()
endif()
coop_add_test(khepera_tests SOURCES khepera_robot_test.cpp LIBS coop::platform_khepera
              coop_fake_libkhepera)
coop_robot_side(khepera_tests)

# The robot file parser of coop-robot (tools/robot).
if(TARGET coop_robot_file)
  coop_add_test(robot_file_tests SOURCES robot_file_test.cpp LIBS coop_robot_file)
  coop_robot_side(robot_file_tests)
endif()
