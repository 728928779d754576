# The simulator's end of the simulator-libkhepera (issue 19): the Unix-socket server that answers
# robot processes' libkhepera calls from the world, and the robot processes' lifetime.
add_library(coop_robot_link STATIC src/server.cpp src/processes.cpp)
add_library(coop::robot_link ALIAS coop_robot_link)
coop_install(coop_robot_link)
target_include_directories(coop_robot_link PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_robot_link PUBLIC coop::platform coop::world
                      PRIVATE coop::khepera_sim_protocol coop::options)
