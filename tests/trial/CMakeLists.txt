if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(test_trial_results SOURCES test_results.cpp LIBS coop::results)
