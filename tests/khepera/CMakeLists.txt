# Khepera IV backend on the libkhepera test double (the double itself is added by
# platform/khepera when no real libkhepera is given).
if(NOT TARGET coop_platform_khepera OR NOT TARGET coop_fake_libkhepera)
  return()
endif()
coop_add_test(khepera_tests SOURCES khepera_robot_test.cpp khepera_faults_test.cpp LIBS coop::platform_khepera
              coop_fake_libkhepera)
coop_robot_side(khepera_tests)

# The robot file parser of coop-robot (tools/robot).
if(TARGET coop_robot_file)
  coop_add_test(robot_file_tests SOURCES robot_file_test.cpp LIBS coop_robot_file)
  coop_robot_side(robot_file_tests)
endif()

# coop-robot's command line: a bad robot file is reported with file, line and key (exit 2).
if(TARGET coop-robot)
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  add_test(NAME coop_robot_bad_file COMMAND coop-robot --check ${data}/typo.robot)
  set_tests_properties(coop_robot_bad_file PROPERTIES WILL_FAIL ON)
  add_test(NAME coop_robot_bad_file_message COMMAND coop-robot --check ${data}/typo.robot)
  set_tests_properties(coop_robot_bad_file_message PROPERTIES
                       PASS_REGULAR_EXPRESSION "typo.robot:4: behaviour: unknown key")
  add_test(NAME coop_robot_check_ok COMMAND coop-robot --check ${data}/ok.robot)
  set_tests_properties(coop_robot_check_ok PROPERTIES PASS_REGULAR_EXPRESSION "ok \\(robot 1, 1 peers\\)")
  add_test(NAME coop_robot_help COMMAND coop-robot --help)
  set_tests_properties(coop_robot_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: coop-robot")
endif()
