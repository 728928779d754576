# The Observer–robot UDP link (C++14, any host): datagram format, sockets, feed/link/publisher.
find_path(COOP_SODIUM_INCLUDE_DIR sodium.h REQUIRED)
# A static executable needs the archive (find_library would pick the .so first).
if(CMAKE_EXE_LINKER_FLAGS MATCHES "(^| )-static( |$)")
  find_library(COOP_SODIUM_LIBRARY NAMES libsodium.a REQUIRED)
else()
  find_library(COOP_SODIUM_LIBRARY NAMES sodium REQUIRED)
endif()

add_library(coop_net STATIC src/datagram.cpp src/udp.cpp src/link.cpp)
add_library(coop::net ALIAS coop_net)
coop_install(coop_net)
target_include_directories(coop_net PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(coop_net SYSTEM PRIVATE ${COOP_SODIUM_INCLUDE_DIR})
target_link_libraries(coop_net PUBLIC coop::platform PRIVATE coop::options ${COOP_SODIUM_LIBRARY})
coop_robot_side(coop_net)
