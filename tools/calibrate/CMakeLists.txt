# coop-calibrate: camera intrinsics from checkerboard photos and the floor plane from one board
# lying on the floor.
if(COOP_ROBOT_ONLY)
  return()
endif()
add_executable(coop-calibrate main.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
target_link_libraries(coop-calibrate PRIVATE coop::tool coop::observer coop::options opencv_imgcodecs)
