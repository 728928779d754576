# The narrow interfaces between behaviours and any robot (C++14, header-only), and the backends.
add_library(coop_platform INTERFACE)
add_library(coop::platform ALIAS coop_platform)
coop_install(coop_platform)
target_include_directories(coop_platform INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(coop_platform INTERFACE cxx_std_14)

# Backends: each subfolder with a CMakeLists.txt (sim/, khepera/, net/, mock/ ...).
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(NOT child STREQUAL "include" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
