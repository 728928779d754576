if(COOP_ROBOT_ONLY)
  return()
endif()
coop_add_test(test_integration SOURCES test_closed_loop.cpp test_cli.cpp test_report.cpp test_lossy_loop.cpp
                                         test_push_vote.cpp test_observer_outage.cpp
              LIBS coop::trial coop::results coop::scenario opencv_imgcodecs)
target_compile_definitions(test_integration PRIVATE COOP_EXE="$<TARGET_FILE:coop>")
add_dependencies(test_integration coop)
if(COOP_SANITIZE)
  target_compile_definitions(test_integration PRIVATE COOP_TEST_UNDER_SANITIZERS=1)
endif()
coop_add_test(test_trace_bytes SOURCES test_trace_bytes.cpp LIBS coop::trial coop::results coop::scenario
              REFERENCE_TESTS)
coop_add_test(test_projected_process SOURCES test_projected_process.cpp
              LIBS coop::trial coop::scenario)
coop_add_benchmark(bench_trial SOURCES bench_trial.cpp LIBS coop::trial coop::scenario)
target_compile_definitions(bench_trial PRIVATE COOP_EXE="$<TARGET_FILE:coop>")
add_dependencies(bench_trial coop)
coop_add_benchmark(bench_scaling SOURCES bench_scaling.cpp LIBS coop::trial coop::scenario)
