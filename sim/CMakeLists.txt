# The simulator: scenario loading, the Box2D world, off-screen rendering, the trial runner.
add_library(coop_sim_headers INTERFACE)
add_library(coop::sim_headers ALIAS coop_sim_headers)
target_include_directories(coop_sim_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coop_sim_headers INTERFACE coop::platform coop::behaviors)

foreach(part IN ITEMS scenario world render projected robot_link trial)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
