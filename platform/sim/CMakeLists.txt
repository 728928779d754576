# The simulated backend: one robot of the Box2D world behind the platform interfaces (C++17).
if(COOP_ROBOT_ONLY OR NOT EXISTS ${PROJECT_SOURCE_DIR}/sim/world/CMakeLists.txt)
  return()
endif()
add_library(coop_platform_sim STATIC src/backend.cpp src/faulty_links.cpp)
add_library(coop::platform_sim ALIAS coop_platform_sim)
coop_install(coop_platform_sim)
target_include_directories(coop_platform_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# coop::world is defined later (sim/ is added after platform/); CMake resolves it at generate time.
target_link_libraries(coop_platform_sim PUBLIC coop::platform coop::world
                      PRIVATE coop::options)
target_compile_features(coop_platform_sim PUBLIC cxx_std_17)
