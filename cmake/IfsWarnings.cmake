# SPDX-License-Identifier: BSD-3-Clause
# Warnings for the project's own targets only; never pushed on consumers.
function(ifs_target_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  endif()
endfunction()
