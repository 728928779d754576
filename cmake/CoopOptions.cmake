# Project-wide compile settings, applied through one interface target.
add_library(coop_options INTERFACE)
add_library(coop::options ALIAS coop_options)
target_compile_options(coop_options INTERFACE
  -Wall -Wextra -Wpedantic
  # Reproducible floating point: no fused multiply-add contraction.
  -ffp-contract=off)
if(COOP_WERROR)
  target_compile_options(coop_options INTERFACE -Werror)
endif()
if(COOP_SANITIZE)
  target_compile_options(coop_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(coop_options INTERFACE -fsanitize=address,undefined)
endif()

# Robot-side code must stay within C++14 (the Khepera SDK's GCC 4.9).
function(coop_robot_side target)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON)
endfunction()
