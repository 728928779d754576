# Tests that read or write pictures and videos link these themselves: the libraries do not
# (sim/render/CMakeLists.txt). A robot-only build has no OpenCV.
if(NOT COOP_ROBOT_ONLY)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
endif()

# Each subfolder is owned by one part of the project; add the ones that exist.
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
