# SPDX-License-Identifier: BSD-3-Clause
# IFS_SANITIZE: sanitizers for every target of this build (GCC or Clang), e.g.
# -DIFS_SANITIZE=address,undefined (scripts/sanitize.sh, the CI's sanitizer job). Any error a
# sanitizer finds ends the process with a non-zero status (-fno-sanitize-recover), so a test
# that triggers one fails. Line tables (-g1) name the source lines in its reports.
set(IFS_SANITIZE "" CACHE STRING "Sanitizers for every target (e.g. address,undefined); empty: none")
if(IFS_SANITIZE)
  if(MSVC)
    message(FATAL_ERROR "IFS_SANITIZE: GCC or Clang only")
  endif()
  add_compile_options(-fsanitize=${IFS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${IFS_SANITIZE})
  message(STATUS "ifs: sanitizers ${IFS_SANITIZE} on every target")
endif()
