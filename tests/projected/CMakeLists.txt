if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(projected_tests SOURCES equivalence_test.cpp lazy_frame_test.cpp noise_model_test.cpp
              LIBS coop::projected coop::trial coop::render coop::world coop::scenario)
