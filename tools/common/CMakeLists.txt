# What every command-line tool shares: the exit-code table and the version (git describe).
add_library(coop_tool INTERFACE)
add_library(coop::tool ALIAS coop_tool)
target_include_directories(coop_tool INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coop_tool INTERFACE coop::version)
