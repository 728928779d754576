# Mock backend: scripted sensors, recorded commands, an optional kinematic robot. For tests.
add_library(coop_platform_mock STATIC src/mock_robot.cpp)
add_library(coop::platform_mock ALIAS coop_platform_mock)
coop_install(coop_platform_mock)
target_include_directories(coop_platform_mock PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_platform_mock PUBLIC coop::platform PRIVATE coop::options)
coop_robot_side(coop_platform_mock)
