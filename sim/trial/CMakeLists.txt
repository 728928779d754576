# The closed loop of one trial: placement, stepping, ticking, rendering, Observer, stop conditions.
find_package(nlohmann_json 3 REQUIRED)
add_library(coop_trial STATIC src/placement.cpp src/stop.cpp src/trial.cpp src/trial_metrics.cpp
                       src/realtime_trial.cpp src/loop_parts.cpp src/media_sink.cpp
                       src/overhead_observer.cpp src/trial_links.cpp src/lazy_source.cpp)
add_library(coop::trial ALIAS coop_trial)
coop_install(coop_trial)
target_include_directories(coop_trial PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coop_trial PUBLIC coop::results coop::scenario coop::world coop::render
                                        coop::observer coop::robot_link
                      PRIVATE coop::platform_sim coop::projected coop::net coop::options
                              nlohmann_json::nlohmann_json)
