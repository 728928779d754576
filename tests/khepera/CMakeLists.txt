# Khepera IV backend on the libkhepera test double (the double itself is added by
# platform/khepera when no real libkhepera is given).
if(NOT TARGET coop_platform_khepera OR NOT TARGET coop_fake_libkhepera)
  return()
endif()
coop_add_test(khepera_tests SOURCES khepera_robot_test.cpp LIBS coop::platform_khepera
              coop_fake_libkhepera)
coop_robot_side(khepera_tests)
