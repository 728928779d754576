# coop-render-frame: renders a scenario's initial scene from the Observer's camera or a robot's eye.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop-render-frame main.cpp)
target_link_libraries(coop-render-frame PRIVATE coop::tool coop::render coop::scenario coop::options)
