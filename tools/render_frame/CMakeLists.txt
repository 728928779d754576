# coop-render-frame: renders a scenario's initial scene from the Observer's camera or a robot's eye.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop-render-frame main.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
target_link_libraries(coop-render-frame PRIVATE coop::tool coop::render coop::scenario coop::options opencv_imgcodecs)
