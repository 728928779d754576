# Which libkhepera 2.1 the Khepera backend links, as the INTERFACE target coop_libkhepera.
# Sets COOP_KHEPERA_IS_FAKE (ON unless it is K-Team's library) and COOP_LIBKHEPERA_FOUND.
#
# COOP_LIBKHEPERA_IMPL picks the implementation:
#   ""      COOP_LIBKHEPERA_DIR if set, else the test double when tests are on (default)
#   dir     K-Team's library in COOP_LIBKHEPERA_DIR
#   fake    the test double, tests/khepera/fake_libkhepera
#   sim     the simulator's libkhepera, platform/khepera_sim (coop run --robots-external)
#   TARGET  any other value: a CMake target with libkhepera 2.1's functions and <khepera/khepera.h>
#           (for example a build that talks to the simulator); treated as a test double.
# COOP_LIBKHEPERA_DIR: K-Team's libkhepera-2.1 folder after `make` (its one build-${TARGET_SYSTEM}/
# is found, e.g. build-khepera-3.18.18-custom/), that build-*/ folder itself, or any folder with
# include/khepera/khepera.h and lib/libkhepera.{a,so}.
# COOP_LIBKHEPERA_STATIC (default: ON when executables link -static): take libkhepera.a even when
# libkhepera.so sits beside it, and add what a static libkhepera needs, as K-Team links its own
# programs: -lv4l2 -ljpeg (libv4l2.a also needs libv4lconvert), -lasound with
# COOP_LIBKHEPERA_ASOUND, then -lpthread -lm.
set(COOP_LIBKHEPERA_IMPL "" CACHE STRING
    "libkhepera to link: empty (auto), dir (COOP_LIBKHEPERA_DIR), fake, sim, or a CMake target")
set(COOP_LIBKHEPERA_DIR "" CACHE PATH
    "K-Team libkhepera-2.1 after make (or its build-*/ folder, or include/ + lib/)")
if(CMAKE_EXE_LINKER_FLAGS MATCHES "(^| )-static( |$)")
  set(_coop_static_exe ON)
else()
  set(_coop_static_exe OFF)
endif()
option(COOP_LIBKHEPERA_STATIC "Link libkhepera.a and its dependencies" ${_coop_static_exe})
option(COOP_LIBKHEPERA_ASOUND "Also link libasound (libkhepera's sound functions)" OFF)

# The folder with include/khepera/khepera.h under `dir`: itself or its one build-*/.
function(coop_libkhepera_prefix dir out)
  if(EXISTS "${dir}/include/khepera/khepera.h")
    set(${out} "${dir}" PARENT_SCOPE)
    return()
  endif()
  file(GLOB builds LIST_DIRECTORIES true "${dir}/build-*")
  set(found "")
  foreach(b IN LISTS builds)
    if(EXISTS "${b}/include/khepera/khepera.h")
      list(APPEND found "${b}")
    endif()
  endforeach()
  list(LENGTH found n)
  if(n EQUAL 1)
    set(${out} "${found}" PARENT_SCOPE)
  elseif(n GREATER 1)
    string(REPLACE ";" "\n  " found "${found}")
    message(FATAL_ERROR "COOP_LIBKHEPERA_DIR=${dir} has several K-Team builds:\n  ${found}\n"
                        "set COOP_LIBKHEPERA_DIR to the one for your robot")
  else()
    message(FATAL_ERROR "COOP_LIBKHEPERA_DIR=${dir}: no include/khepera/khepera.h there nor in "
                        "a build-*/ folder (run K-Team's make in libkhepera-2.1 first)")
  endif()
endfunction()

# A library the static libkhepera.a needs, from the target's usual places (sysroot, multiarch).
function(coop_libkhepera_dependency var name package)
  if(_coop_static_exe)
    set(names lib${name}.a)
  else()
    set(names ${name})
  endif()
  find_library(${var} NAMES ${names})
  if(NOT ${var})
    message(FATAL_ERROR "a static libkhepera.a needs lib${name} for the target (${names} not "
                        "found; Debian: apt-get install ${package}:armhf)")
  endif()
endfunction()

function(coop_use_kteam_libkhepera)
  coop_libkhepera_prefix("${COOP_LIBKHEPERA_DIR}" prefix)
  # NO_CMAKE_FIND_ROOT_PATH: the Poky toolchain's ONLY mode would re-root a folder outside its
  # sysroot and find nothing.
  find_path(COOP_LIBKHEPERA_INCLUDE khepera/khepera.h PATHS "${prefix}/include" NO_DEFAULT_PATH
            NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  if(COOP_LIBKHEPERA_STATIC)
    set(names libkhepera.a)  # find_library would take libkhepera.so beside it
  else()
    set(names khepera)
  endif()
  find_library(COOP_LIBKHEPERA_LIBRARY NAMES ${names} PATHS "${prefix}/lib" NO_DEFAULT_PATH
               NO_CMAKE_FIND_ROOT_PATH)
  if(NOT COOP_LIBKHEPERA_LIBRARY)
    message(FATAL_ERROR "${prefix}/lib has no ${names} (COOP_LIBKHEPERA_STATIC=${COOP_LIBKHEPERA_STATIC})")
  endif()
  add_library(coop_libkhepera INTERFACE)
  target_include_directories(coop_libkhepera SYSTEM INTERFACE ${COOP_LIBKHEPERA_INCLUDE})
  set(deps "")
  if(COOP_LIBKHEPERA_STATIC)
    coop_libkhepera_dependency(COOP_LIBV4L2_LIBRARY v4l2 libv4l-dev)
    coop_libkhepera_dependency(COOP_LIBV4LCONVERT_LIBRARY v4lconvert libv4l-dev)
    coop_libkhepera_dependency(COOP_LIBJPEG_LIBRARY jpeg libjpeg-dev)
    list(APPEND deps ${COOP_LIBV4L2_LIBRARY} ${COOP_LIBV4LCONVERT_LIBRARY} ${COOP_LIBJPEG_LIBRARY})
    if(COOP_LIBKHEPERA_ASOUND)
      coop_libkhepera_dependency(COOP_LIBASOUND_LIBRARY asound libasound2-dev)
      list(APPEND deps ${COOP_LIBASOUND_LIBRARY})
    endif()
    list(APPEND deps ${CMAKE_DL_LIBS} rt)
  endif()
  find_package(Threads REQUIRED)
  target_link_libraries(coop_libkhepera INTERFACE ${COOP_LIBKHEPERA_LIBRARY} ${deps}
                                                  Threads::Threads m)
  message(STATUS "libkhepera: ${COOP_LIBKHEPERA_LIBRARY} (${COOP_LIBKHEPERA_INCLUDE})")
endfunction()

set(COOP_LIBKHEPERA_FOUND ON)
set(COOP_KHEPERA_IS_FAKE ON)
set(_coop_impl "${COOP_LIBKHEPERA_IMPL}")
if(_coop_impl STREQUAL "")
  if(COOP_LIBKHEPERA_DIR)
    set(_coop_impl dir)
  elseif(COOP_BUILD_TESTS)
    set(_coop_impl fake)
  endif()
endif()
if(_coop_impl STREQUAL "dir")
  if(NOT COOP_LIBKHEPERA_DIR)
    message(FATAL_ERROR "COOP_LIBKHEPERA_IMPL=dir needs COOP_LIBKHEPERA_DIR")
  endif()
  coop_use_kteam_libkhepera()
  set(COOP_KHEPERA_IS_FAKE OFF)
elseif(_coop_impl STREQUAL "fake")
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/khepera/fake_libkhepera
                   ${CMAKE_BINARY_DIR}/fake_libkhepera)
  add_library(coop_libkhepera INTERFACE)
  target_link_libraries(coop_libkhepera INTERFACE coop_fake_libkhepera)
elseif(_coop_impl STREQUAL "sim")
  add_library(coop_libkhepera INTERFACE)  # the simulator's libkhepera (platform/khepera_sim)
  target_link_libraries(coop_libkhepera INTERFACE coop_libkhepera_sim)
  message(STATUS "libkhepera: the simulator's (platform/khepera_sim)")
elseif(_coop_impl)
  add_library(coop_libkhepera INTERFACE)
  target_link_libraries(coop_libkhepera INTERFACE ${_coop_impl})
  message(STATUS "libkhepera: CMake target ${_coop_impl} (not K-Team's)")
else()
  set(COOP_LIBKHEPERA_FOUND OFF)
endif()
if(TARGET coop_libkhepera)
  add_library(coop::libkhepera ALIAS coop_libkhepera)
endif()
