# coop-observe: the Observer on a real webcam (V4L2), a video file or an image folder.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop-observe main.cpp source.cpp)
target_link_libraries(coop-observe PRIVATE coop::tool coop::observer coop::net coop::options)
# Thresholds from a scenario file's observer: section when the scenario loader is built.
if(TARGET coop_scenario)
  target_link_libraries(coop-observe PRIVATE coop::scenario)
  target_compile_definitions(coop-observe PRIVATE COOP_HAVE_SCENARIO=1)
endif()
