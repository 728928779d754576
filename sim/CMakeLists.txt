# The simulator: scenario loading, the Box2D world, off-screen rendering, records, the trial
# runner. Each part is one library with its own include/ folder.
foreach(part IN ITEMS scenario world render projected robot_link results trial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
