# coop: run one trial, run a batch over worker processes or as a Slurm job array, sweep a grid,
# summarise a results folder and write its HTML report.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop main.cpp options.cpp run.cpp run_external.cpp batch.cpp summarize.cpp
                    campaign.cpp sweep.cpp slurm.cpp report.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(coop PRIVATE coop::trial coop::scenario coop::options coop::tool yaml-cpp
                                   nlohmann_json::nlohmann_json)
# The plotting script coop runs (sim/results/src/plots.cpp finds it at PREFIX/share/coop-transport
# beside PREFIX/bin/coop, else in the source tree).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plots/coop_plots.py DESTINATION share/coop-transport)
