# cmake -DEXE=... -DARGS="a;b" -DCODE=n [-DMATCH=regex] [-DSTREAM=stdout|stderr] -P expect_exit.cmake
# Runs EXE with ARGS and fails unless it exits with CODE and (optionally) prints MATCH.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${CODE}")
  message(FATAL_ERROR "expected exit ${CODE}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED MATCH)
  if(NOT "${out}${err}" MATCHES "${MATCH}")
    message(FATAL_ERROR "output does not match '${MATCH}'\nstdout: ${out}\nstderr: ${err}")
  endif()
endif()
