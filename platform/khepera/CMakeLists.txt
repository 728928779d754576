# The Khepera IV backend (C++14). Built only when a libkhepera is given: the user's copy
# (COOP_LIBKHEPERA_DIR with include/ and lib/) or, for host tests and CI, the test double
# under tests/khepera/fake_libkhepera (used when COOP_LIBKHEPERA_DIR is empty and tests are on).
set(COOP_LIBKHEPERA_DIR "" CACHE PATH "K-Team libkhepera 2.1 (folder with include/ and lib/)")

# COOP_LIBKHEPERA_IMPL=sim: the simulator's libkhepera (platform/khepera_sim, issue 19).
set(COOP_LIBKHEPERA_IMPL "" CACHE STRING "sim: link the simulator-libkhepera instead")
if(COOP_LIBKHEPERA_IMPL STREQUAL "sim")
  add_library(coop_libkhepera INTERFACE)
  target_link_libraries(coop_libkhepera INTERFACE coop_libkhepera_sim)
  set(COOP_KHEPERA_IS_FAKE ON)  # not K-Team's: coop-flash refuses it without --allow-test-double
elseif(COOP_LIBKHEPERA_DIR)
  find_path(COOP_LIBKHEPERA_INCLUDE khepera/khepera.h PATHS ${COOP_LIBKHEPERA_DIR}/include
            NO_DEFAULT_PATH REQUIRED)
  find_library(COOP_LIBKHEPERA_LIBRARY khepera PATHS ${COOP_LIBKHEPERA_DIR}/lib NO_DEFAULT_PATH
               REQUIRED)
  add_library(coop_libkhepera INTERFACE)
  target_include_directories(coop_libkhepera SYSTEM INTERFACE ${COOP_LIBKHEPERA_INCLUDE})
  find_package(Threads REQUIRED)
  target_link_libraries(coop_libkhepera INTERFACE ${COOP_LIBKHEPERA_LIBRARY} Threads::Threads m)
  set(COOP_KHEPERA_IS_FAKE OFF)
elseif(COOP_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/khepera/fake_libkhepera
                   ${CMAKE_BINARY_DIR}/fake_libkhepera)
  add_library(coop_libkhepera INTERFACE)
  target_link_libraries(coop_libkhepera INTERFACE coop_fake_libkhepera)
  set(COOP_KHEPERA_IS_FAKE ON)
else()
  message(STATUS "Khepera IV backend off: set COOP_LIBKHEPERA_DIR to your libkhepera 2.1")
  return()
endif()
find_package(Threads REQUIRED)
add_library(coop_platform_khepera STATIC src/khepera_robot.cpp src/stop_signal.cpp)
add_library(coop::platform_khepera ALIAS coop_platform_khepera)
target_include_directories(coop_platform_khepera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coop_platform_khepera PUBLIC coop::platform coop_libkhepera Threads::Threads
                                            PRIVATE coop::options)
target_compile_definitions(coop_platform_khepera PUBLIC
                           COOP_KHEPERA_FAKE=$<BOOL:${COOP_KHEPERA_IS_FAKE}>)
coop_robot_side(coop_platform_khepera)
