# The Khepera IV backend (C++14). Built only when a libkhepera is given: the user's copy
# (COOP_LIBKHEPERA_DIR: K-Team's libkhepera-2.1 after make), another implementation
# (COOP_LIBKHEPERA_IMPL=<target>) or, for host tests and CI, the test double under
# tests/khepera/fake_libkhepera. cmake/CoopLibkhepera.cmake says how each is found and linked.
include(CoopLibkhepera)
if(NOT COOP_LIBKHEPERA_FOUND)
  message(STATUS "Khepera IV backend off: set COOP_LIBKHEPERA_DIR to your libkhepera 2.1")
  return()
endif()
find_package(Threads REQUIRED)
add_library(coop_platform_khepera STATIC src/khepera_robot.cpp src/stop_signal.cpp)
add_library(coop::platform_khepera ALIAS coop_platform_khepera)
target_include_directories(coop_platform_khepera PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_platform_khepera PUBLIC coop::platform coop_libkhepera Threads::Threads
                                            PRIVATE coop::options)
target_compile_definitions(coop_platform_khepera PUBLIC
                           COOP_KHEPERA_FAKE=$<BOOL:${COOP_KHEPERA_IS_FAKE}>)
coop_robot_side(coop_platform_khepera)
