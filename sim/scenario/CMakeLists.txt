# Scenario files: YAML → coop::sim::Scenario, with extends, --set overrides and validation.
find_package(yaml-cpp REQUIRED)

add_library(coop_scenario STATIC
  src/tree.cpp
  src/reader.cpp
  src/key_ranges.cpp
  src/clearance.cpp
  src/decode_world.cpp
  src/decode_sensing.cpp
  src/checks.cpp
  src/camera_model.cpp
  src/loader.cpp)
add_library(coop::scenario ALIAS coop_scenario)
coop_install(coop_scenario)
target_include_directories(coop_scenario PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_scenario PUBLIC coop::platform coop::behaviors coop::observer_config PRIVATE yaml-cpp coop::options)
