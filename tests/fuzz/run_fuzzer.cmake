# Runs one libFuzzer harness for a bounded number of inputs over a scratch copy of its seed
# corpus. libFuzzer adds what it finds to the first corpus folder and writes crash reproducers
# next to -artifact_prefix, so both point into the build tree.
# Usage: cmake -DHARNESS=... -DCORPUS=... -DWORK_DIR=... -DRUNS=N -P run_fuzzer.cmake
foreach(var HARNESS CORPUS WORK_DIR RUNS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: ${var} is not set")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus ${WORK_DIR}/artifacts)
file(GLOB seeds ${CORPUS}/*)
if(NOT seeds)
  message(FATAL_ERROR "run_fuzzer.cmake: no seed files in ${CORPUS}")
endif()
file(COPY ${seeds} DESTINATION ${WORK_DIR}/corpus)
execute_process(
  COMMAND ${HARNESS} -runs=${RUNS} -seed=1 -print_final_stats=1
    -artifact_prefix=${WORK_DIR}/artifacts/ ${WORK_DIR}/corpus
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK_DIR}/artifacts/*)
  message(FATAL_ERROR "${HARNESS} failed (exit ${rc}); reproducers: ${artifacts}")
endif()
