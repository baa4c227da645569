# SPDX-License-Identifier: BSD-3-Clause
# Runs CMD (program and arguments separated by '|') and passes only when it exits with status
# EXIT (not a crash or a signal) and its stderr contains MESSAGE:
#   cmake "-DCMD=prog|arg1|arg2" -DEXIT=1 "-DMESSAGE=text" -P expect_failure.cmake
string(REPLACE "|" ";" cmd "${CMD}")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit status: ${rc}\nstdout: ${out}\nstderr: ${err}")
if(NOT rc STREQUAL "${EXIT}")
  message(FATAL_ERROR "expected exit status ${EXIT}, got '${rc}'")
endif()
string(FIND "${err}" "${MESSAGE}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "stderr does not contain '${MESSAGE}'")
endif()
