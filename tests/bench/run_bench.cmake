# Shared by the bench checks: run_bench(TIMEOUT ARGS...) runs `${LITSTREAM} bench ARGS...
# --json ${OUT}`, prints its table, fails on a non-zero exit or a missing OUT, and leaves the
# table in `out` and the JSON text in `doc`.
macro(run_bench timeout)
  file(REMOVE "${OUT}")
  execute_process(COMMAND "${LITSTREAM}" bench ${ARGN} --json "${OUT}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${timeout})
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "litstream bench ${ARGN} exited with ${rc}\n${err}")
  endif()
  if(NOT EXISTS "${OUT}")
    message(FATAL_ERROR "litstream bench wrote no ${OUT}")
  endif()
  file(READ "${OUT}" doc)
endmacro()
