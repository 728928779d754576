# A project outside the source tree that uses an installed coop (tools/install-test.sh):
# find_package(coop) and the exported targets are all it needs.
cmake_minimum_required(VERSION 3.25)
project(coop_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(coop 0.1 REQUIRED)

# A controller on the mock backend: behaviours and platform interfaces only.
add_executable(mock_controller mock_controller.cpp)
target_link_libraries(mock_controller PRIVATE coop::behaviors coop::platform coop::platform_mock)

# One short simulated trial from an installed scenario file.
add_executable(one_trial one_trial.cpp)
target_link_libraries(one_trial PRIVATE coop::trial coop::scenario)
