# A libkhepera 2.1 that is the simulator (issue 19): coop-robot linked with it drives a simulated
# Khepera IV in `coop run --robots-external`. Robot-side C (C++14, no dependencies), so it
# cross-builds for armhf with the robot program. It implements the declarations of the test
# double's header (the exact set the Khepera backend calls), so a function the backend starts
# calling without a simulated counterpart fails at link time.
add_library(coop_khepera_sim_protocol INTERFACE)
add_library(coop::khepera_sim_protocol ALIAS coop_khepera_sim_protocol)
coop_install(coop_khepera_sim_protocol)
target_include_directories(coop_khepera_sim_protocol INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

add_library(coop_libkhepera_sim STATIC src/libkhepera_sim.cpp)
add_library(coop::libkhepera_sim ALIAS coop_libkhepera_sim)
target_include_directories(coop_libkhepera_sim SYSTEM PUBLIC
                           ${PROJECT_SOURCE_DIR}/tests/khepera/fake_libkhepera/include)
find_package(Threads REQUIRED)
target_link_libraries(coop_libkhepera_sim PUBLIC Threads::Threads
                      PRIVATE coop::khepera_sim_protocol coop::options)
coop_robot_side(coop_libkhepera_sim)
