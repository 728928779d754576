find_package(GTest REQUIRED)
include(GoogleTest)

# coop_add_test(name SOURCES a.cpp b.cpp LIBS lib1 lib2): one GoogleTest executable, its tests
# discovered by CTest. Tests run from the source root so they find scenarios/ by relative path.
function(coop_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} coop::options GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "COOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# coop_add_benchmark(name SOURCES ... LIBS ...): a Google Benchmark executable (not a test).
function(coop_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} coop::options benchmark::benchmark_main)
endfunction()
