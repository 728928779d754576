if(COOP_ROBOT_ONLY)
  return()
endif()

coop_add_test(world_tests
  SOURCES drive_test.cpp box_test.cpp ir_test.cpp bump_test.cpp determinism_test.cpp
          geometry_test.cpp
  LIBS coop::world coop::behaviors REFERENCE_TESTS)

coop_add_benchmark(bench_world SOURCES bench_world.cpp LIBS coop::world)
