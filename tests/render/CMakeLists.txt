if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(render_tests
  SOURCES accuracy_test.cpp eye_test.cpp overhead_test.cpp products_test.cpp
  LIBS coop::render coop::world)
coop_add_benchmark(bench_render SOURCES bench_render.cpp LIBS coop::render)
