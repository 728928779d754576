# coop-robot: the behaviours on a Khepera IV (C++14). Needs the Khepera backend, i.e. a
# libkhepera (COOP_LIBKHEPERA_DIR) or the test double (tests on).
add_library(coop_robot_file STATIC robot_file.cpp)
add_library(coop::robot_file ALIAS coop_robot_file)
target_include_directories(coop_robot_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coop_robot_file PUBLIC coop::behaviors PRIVATE coop::options)
coop_robot_side(coop_robot_file)

if(NOT TARGET coop_platform_khepera)
  return()
endif()
add_executable(coop-robot main.cpp)
target_link_libraries(coop-robot PRIVATE coop::tool coop_robot_file coop::platform_khepera coop::net
                                         coop::behaviors coop::options)
coop_robot_side(coop-robot)
