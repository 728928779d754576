# Trial records, summaries and plots (no simulator needed: `coop summarize` and tests use it alone).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
add_library(coop_results STATIC src/record.cpp src/stats.cpp src/summary.cpp src/plots.cpp)
add_library(coop::results ALIAS coop_results)
target_include_directories(coop_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coop_results PUBLIC coop::sim_headers coop::behaviors ${OpenCV_LIBS}
                      PRIVATE coop::observer nlohmann_json::nlohmann_json coop::options)

# The closed loop of one trial: placement, stepping, ticking, rendering, Observer, stop conditions.
add_library(coop_trial STATIC src/placement.cpp src/stop.cpp src/trial.cpp src/trial_metrics.cpp
                       src/realtime_trial.cpp src/loop_parts.cpp)
add_library(coop::trial ALIAS coop_trial)
target_link_libraries(coop_trial PUBLIC coop::results coop::sim_headers coop::render coop::robot_link
                      PRIVATE coop::platform_sim coop::world coop::observer coop::projected coop::net coop::scenario
                              coop::options)
