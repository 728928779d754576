# `cmake --install`: the libraries as the package coop (find_package(coop) gives coop::<name>),
# their public headers, the command-line tools and the shipped scenarios.
#
# A library installs itself with coop_install(target) next to its add_library; the top
# CMakeLists.txt calls coop_install_package() once everything is defined.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(COOP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/coop)

# coop_install(coop_<name> [HEADERS dir]): exports the target as coop::<name> and installs the
# public headers under `dir` (default: include/ beside the calling CMakeLists.txt, if any).
function(coop_install target)
  cmake_parse_arguments(ARG "" "HEADERS" "" ${ARGN})
  string(REGEX REPLACE "^coop_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT coopTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(NOT ARG_HEADERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    set(ARG_HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  if(ARG_HEADERS)
    install(DIRECTORY ${ARG_HEADERS}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

function(coop_install_package)
  # The programs (coop-robot only when it is built on a real or simulated libkhepera, not on
  # the test double).
  foreach(tool IN ITEMS coop coop-observe coop-calibrate coop-render-frame coop-world-demo)
    if(TARGET ${tool})
      install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
  endforeach()
  if(TARGET coop-robot AND NOT TARGET coop_fake_libkhepera)
    install(TARGETS coop-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/flash/coop-flash
          DESTINATION ${CMAKE_INSTALL_BINDIR})
  # Scenario files extend each other by relative path: the folder goes as a whole.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/coop/scenarios)

  install(EXPORT coopTargets NAMESPACE coop:: DESTINATION ${COOP_INSTALL_CMAKEDIR})
  # The public dependencies the exported targets name (a robot-only build has none of these).
  if(COOP_ROBOT_ONLY)
    set(COOP_FIND_DEPENDENCIES "")
  else()
    set(COOP_FIND_DEPENDENCIES [[
find_dependency(Threads)
find_dependency(OpenCV COMPONENTS core imgproc calib3d)
find_dependency(box2d 2.4.1 CONFIG)
find_dependency(yaml-cpp)
find_dependency(nlohmann_json 3)]])
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coopConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/coopConfig.cmake
                                INSTALL_DESTINATION ${COOP_INSTALL_CMAKEDIR})
  # 0.x: a minor version may break the interfaces.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/coopConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/coopConfig.cmake ${PROJECT_BINARY_DIR}/coopConfigVersion.cmake
          DESTINATION ${COOP_INSTALL_CMAKEDIR})
endfunction()
