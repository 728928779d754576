# The robot program in the loop (issue 19): the simulator-libkhepera against its server, the
# robot processes' lifetime, and a short paced trial with real coop-robot processes.
if(COOP_ROBOT_ONLY OR NOT TARGET coop_trial)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
coop_add_test(robot_link_tests SOURCES libkhepera_sim_test.cpp processes_test.cpp
              realtime_parse_test.cpp
              LIBS coop::libkhepera_sim coop::robot_link coop::trial coop::scenario coop::world
                   nlohmann_json::nlohmann_json)

# coop-robot as tools/robot builds it, from the same sources and the same backend sources, but
# linked with the simulator-libkhepera (this build's coop-robot has the test double). Copied
# from the targets' own properties, so a source file added there is picked up here.
if(NOT TARGET coop_platform_khepera OR NOT TARGET coop-robot)
  return()
endif()
function(coop_sources_of target out)
  get_target_property(dir ${target} SOURCE_DIR)
  get_target_property(srcs ${target} SOURCES)
  set(abs "")
  foreach(s IN LISTS srcs)
    if(IS_ABSOLUTE "${s}")
      list(APPEND abs "${s}")
    else()
      list(APPEND abs "${dir}/${s}")
    endif()
  endforeach()
  set(${out} ${abs} PARENT_SCOPE)
endfunction()
function(coop_copy_on_sim copy target)
  get_target_property(libs ${target} LINK_LIBRARIES)
  list(TRANSFORM libs REPLACE "^coop_libkhepera$" "coop_libkhepera_sim")
  list(TRANSFORM libs REPLACE "^coop::platform_khepera$" "coop_platform_khepera_on_sim")
  target_link_libraries(${copy} PRIVATE ${libs})
  get_target_property(inc ${target} INCLUDE_DIRECTORIES)
  if(inc)
    target_include_directories(${copy} PRIVATE ${inc})
  endif()
  coop_robot_side(${copy})
endfunction()

coop_sources_of(coop_platform_khepera kh_src)
add_library(coop_platform_khepera_on_sim STATIC ${kh_src})
add_library(coop::platform_khepera_on_sim ALIAS coop_platform_khepera_on_sim)
coop_copy_on_sim(coop_platform_khepera_on_sim coop_platform_khepera)
get_target_property(kh_pub coop_platform_khepera INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(coop_platform_khepera_on_sim PUBLIC ${kh_pub})
target_link_libraries(coop_platform_khepera_on_sim PUBLIC coop::platform coop_libkhepera_sim)
target_compile_definitions(coop_platform_khepera_on_sim PUBLIC COOP_KHEPERA_FAKE=1)

coop_sources_of(coop-robot robot_src)
add_executable(coop-robot-on-sim ${robot_src})
coop_copy_on_sim(coop-robot-on-sim coop-robot)

coop_add_test(robot_in_loop_tests SOURCES robot_in_loop_test.cpp
              LIBS coop::trial coop::scenario)
target_compile_definitions(robot_in_loop_tests PRIVATE
                           COOP_ROBOT_ON_SIM="$<TARGET_FILE:coop-robot-on-sim>")
add_dependencies(robot_in_loop_tests coop-robot-on-sim)
