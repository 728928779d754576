# coop: run one trial, run a batch over worker processes, summarise a results folder.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop main.cpp options.cpp run.cpp run_external.cpp batch.cpp summarize.cpp)
target_link_libraries(coop PRIVATE coop::trial coop::scenario coop::options)
