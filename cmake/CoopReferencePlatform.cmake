# The reference platform: the machine kind the golden values were taken on (Debian 12 x86-64,
# Debian's Box2D 2.4.1). Bit-exact physics and trace bytes depend on the compiler, libm and
# Box2D build, so the tests that compare against fixed hashes hold there only; the
# same-seed-same-result tests hold everywhere. Sets COOP_ON_REFERENCE_PLATFORM.
set(COOP_ON_REFERENCE_PLATFORM OFF)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND EXISTS /etc/os-release)
  file(STRINGS /etc/os-release coop_os_id REGEX "^ID=")
  file(STRINGS /etc/os-release coop_os_version REGEX "^VERSION_ID=")
  find_package(box2d CONFIG QUIET)
  if(coop_os_id MATCHES "^ID=\"?debian\"?$" AND coop_os_version MATCHES "^VERSION_ID=\"?12\"?$"
     AND box2d_VERSION VERSION_EQUAL 2.4.1)
    set(COOP_ON_REFERENCE_PLATFORM ON)
  endif()
endif()
