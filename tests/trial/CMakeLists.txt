if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(test_trial_results SOURCES test_results.cpp test_records.cpp test_plots.cpp
              LIBS coop::results opencv_imgcodecs)
coop_add_test(test_trial_units SOURCES test_placement.cpp test_stop.cpp test_sim_backend.cpp
              LIBS coop::trial coop::platform_sim coop::scenario coop::world)
coop_add_test(test_observer_endon SOURCES test_observer_endon.cpp
              LIBS coop::trial coop::scenario coop::render coop::observer)
coop_add_test(test_trial_object SOURCES test_trial_object.cpp LIBS coop::trial coop::scenario)
