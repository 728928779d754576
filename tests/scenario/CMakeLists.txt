if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(scenario_tests
  SOURCES shipped_test.cpp loader_test.cpp errors_test.cpp camera_test.cpp hostile_test.cpp
  LIBS coop::scenario)
