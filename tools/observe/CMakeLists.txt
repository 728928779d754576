# coop-observe: the Observer on a real webcam (V4L2), a video file or an image folder.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop-observe main.cpp source.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
# --scenario reads the thresholds with the scenario loader (YAML only: no world, no renderer).
target_link_libraries(coop-observe PRIVATE coop::tool coop::observer coop::scenario coop::net
                                           coop::options opencv_imgcodecs opencv_videoio)
