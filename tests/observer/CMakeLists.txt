# The Observer: pipeline, board, calibration, floor mapper, metrics, the coop-observe tool.
find_package(Threads REQUIRED)
coop_add_test(observer_test
  SOURCES detector_test.cpp board_test.cpp calibration_test.cpp metrics_test.cpp
  LIBS coop::observer Threads::Threads)

coop_add_benchmark(bench_observer SOURCES bench_observer.cpp LIBS coop::observer)
