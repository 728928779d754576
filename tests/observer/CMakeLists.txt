if(COOP_ROBOT_ONLY)
  return()
endif()

# The Observer: pipeline, board, calibration, floor mapper, metrics, the coop-observe and
# coop-calibrate tools.
find_package(Threads REQUIRED)
coop_add_test(observer_test
  SOURCES detector_test.cpp split_test.cpp board_test.cpp calibration_test.cpp metrics_test.cpp
          noisy_classes_test.cpp
  LIBS coop::observer Threads::Threads opencv_imgcodecs)

if(TARGET coop-observe AND TARGET coop-calibrate)
  coop_add_test(observer_tools_test SOURCES tools_test.cpp LIBS coop::observer opencv_imgcodecs)
  target_compile_definitions(observer_tools_test PRIVATE
    COOP_OBSERVE_BIN="$<TARGET_FILE:coop-observe>" COOP_CALIBRATE_BIN="$<TARGET_FILE:coop-calibrate>")
  add_dependencies(observer_tools_test coop-observe coop-calibrate)
endif()

coop_add_benchmark(bench_observer SOURCES bench_observer.cpp LIBS coop::observer)

# Against the simulator's rendered frames (when the renderer and the scenario loader are built).
if(TARGET coop_render AND TARGET coop_scenario)
  coop_add_test(observer_rendered_test SOURCES rendered_test.cpp
                LIBS coop::observer coop::render coop::scenario)
endif()
