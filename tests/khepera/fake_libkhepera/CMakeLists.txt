# The libkhepera 2.1 test double (host tests and CI cross builds). Never flash a robot program
# linked with it: coop-robot says so in --help and at start.
add_library(coop_fake_libkhepera STATIC fake_libkhepera.cpp)
add_library(coop::fake_libkhepera ALIAS coop_fake_libkhepera)
target_include_directories(coop_fake_libkhepera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(coop_fake_libkhepera PUBLIC Threads::Threads PRIVATE coop::options)
coop_robot_side(coop_fake_libkhepera)
