# libFuzzer targets (clang only): `tools/fuzz.sh` configures a clang build with
# -DCOOP_BUILD_FUZZERS=ON and every library instrumented, builds each fuzz_* target and runs it
# on its seed corpus `corpus/<target>/` (and `<target>.dict` if present).
# Add a fuzzer with one line: coop_add_fuzzer(fuzz_<thing> LIBS <libraries>) for fuzz_<thing>.cpp.
if(COOP_ROBOT_ONLY)
  return()
endif()

# The property test beside the fuzzers: 1,000 random valid scenarios through the same
# world-step-metrics path as fuzz_scenario (exercise.hpp). A minute or two under sanitizers.
coop_add_test(property_tests SOURCES property_test.cpp
              LIBS coop::scenario coop::world coop::observer)

if(NOT COOP_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COOP_BUILD_FUZZERS needs clang (CC=clang-14 CXX=clang++-14)")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "Libraries are not coverage-instrumented: add -fsanitize=fuzzer-no-link,address,"
                  "undefined to CMAKE_CXX_FLAGS (tools/fuzz.sh does)")
endif()

set_property(GLOBAL PROPERTY coop_fuzzers "")
function(coop_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
                                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} coop::options)
  set_property(GLOBAL APPEND PROPERTY coop_fuzzers ${name})
endfunction()

coop_add_fuzzer(fuzz_scenario LIBS coop::scenario coop::world coop::observer)
coop_add_fuzzer(fuzz_datagram LIBS coop::net)

# The list tools/fuzz.sh runs: one "name path" line per fuzzer.
get_property(fuzzers GLOBAL PROPERTY coop_fuzzers)
set(lines "")
foreach(f IN LISTS fuzzers)
  string(APPEND lines "${f} $<TARGET_FILE:${f}>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz_targets.txt CONTENT "${lines}")
