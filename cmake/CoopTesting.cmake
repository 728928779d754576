find_package(GTest REQUIRED)
include(GoogleTest)

# coop_add_test(name SOURCES a.cpp b.cpp LIBS lib1 lib2 [REFERENCE_TESTS]): one GoogleTest
# executable, its tests discovered by CTest. Tests run from the source root so they find
# scenarios/ by relative path. With REFERENCE_TESTS, the tests named ReferencePlatform* (golden
# values that hold only on the reference platform, cmake/CoopReferencePlatform.cmake) get the
# label reference-platform and are registered only when COOP_REFERENCE_TESTS is ON.
function(coop_add_test name)
  cmake_parse_arguments(ARG "REFERENCE_TESTS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} coop::options GTest::gtest GTest::gmock GTest::gtest_main)
  # Helpers every suite may use (temporary folders, the trials' GL context).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  set(env ENVIRONMENT "COOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(NOT ARG_REFERENCE_TESTS)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES ${env})
    return()
  endif()
  # Listed when ctest runs (PRE_TEST), so flipping COOP_REFERENCE_TESTS needs no relink.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       TEST_FILTER "-*.ReferencePlatform*" TEST_LIST ${name}_TESTS
                       DISCOVERY_MODE PRE_TEST PROPERTIES ${env})
  if(COOP_REFERENCE_TESTS)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         TEST_FILTER "*.ReferencePlatform*" TEST_LIST ${name}_REFERENCE_TESTS
                         DISCOVERY_MODE PRE_TEST PROPERTIES ${env} LABELS reference-platform)
  endif()
endfunction()

# coop_add_benchmark(name SOURCES ... LIBS ...): a Google Benchmark executable (not a test).
function(coop_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} coop::options benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endfunction()
