# The thesis's behaviours: C++14, platform interfaces only, ticked with the time passed in.
file(GLOB behaviors_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coop_behaviors STATIC ${behaviors_sources})
add_library(coop::behaviors ALIAS coop_behaviors)
coop_install(coop_behaviors)
target_include_directories(coop_behaviors PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_behaviors PUBLIC coop::platform PRIVATE coop::options)
coop_robot_side(coop_behaviors)
