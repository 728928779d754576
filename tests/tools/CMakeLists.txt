# The command-line helper every tool shares, and each tool's answer to a bad value.
coop_add_test(tool_args_test SOURCES args_test.cpp LIBS coop::tool)

if(COOP_ROBOT_ONLY)
  return()
endif()
set(tools coop coop-observe coop-calibrate coop-render-frame coop-world-demo coop-robot)
foreach(t IN LISTS tools)
  if(NOT TARGET ${t})
    return()
  endif()
endforeach()
coop_add_test(tool_flags_test SOURCES flags_test.cpp)
target_compile_definitions(tool_flags_test PRIVATE
  COOP_BIN="$<TARGET_FILE:coop>" COOP_OBSERVE_BIN="$<TARGET_FILE:coop-observe>"
  COOP_CALIBRATE_BIN="$<TARGET_FILE:coop-calibrate>"
  COOP_RENDER_FRAME_BIN="$<TARGET_FILE:coop-render-frame>"
  COOP_WORLD_DEMO_BIN="$<TARGET_FILE:coop-world-demo>" COOP_ROBOT_BIN="$<TARGET_FILE:coop-robot>")
add_dependencies(tool_flags_test ${tools})
