# The Box2D world: arena, box on a friction map, goal, Khepera IV drive, IR ring, bumps.
find_package(box2d 2.4.1 CONFIG REQUIRED)

add_library(coop_world STATIC
  src/world.cpp
  src/build.cpp
  src/drive.cpp
  src/ir.cpp
  src/geometry.cpp)
add_library(coop::world ALIAS coop_world)
coop_install(coop_world)
target_include_directories(coop_world PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(coop_world PUBLIC coop::scenario box2d::box2d PRIVATE coop::options)
