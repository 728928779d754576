if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(render_tests
  SOURCES accuracy_test.cpp eye_test.cpp incremental_test.cpp overhead_test.cpp products_test.cpp
  LIBS coop::render coop::world opencv_imgcodecs opencv_videoio)
# The shipped scenario files, through the scenario loader.
coop_add_test(render_scenario_tests SOURCES scenario_files_test.cpp LIBS coop::render coop::scenario)
coop_add_benchmark(bench_render SOURCES bench_render.cpp LIBS coop::render)
# The lens map against its earlier whole-frame construction (lens.hpp is internal to render).
coop_add_test(render_lens_tests SOURCES lens_test.cpp LIBS coop::render)
target_include_directories(render_lens_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/render/src)
