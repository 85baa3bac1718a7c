# Runs one libFuzzer harness for a bounded number of inputs, starting from its seed corpus.
# The same commit gives the same executions, coverage and corpus on any machine and from any
# folder:
#  - a fixed -seed and -runs, and no time-based step (-reload=0: no corpus re-reads on a timer);
#  - the seeds passed as -seed_inputs in sorted name order, because libFuzzer sorts its
#    starting inputs by size alone, so a corpus folder's directory order would break ties;
#  - no mutations from compared values (-use_cmp=0): the sanitizers' checks compare addresses
#    (UBSan's pointer-overflow check, for one), and where the stack starts moves with the length
#    of the command line and the environment, so those values differ by folder and machine;
#    coverage alone still steers (the long run in the README keeps -use_cmp);
#  - address-space randomization off (setarch -R), and no stack-depth coverage (CMakeLists.txt);
#  - the harnesses name their scratch and asset files by relative paths (fuzz_scratch.hpp).
# libFuzzer adds what it finds to WORK_DIR/corpus and writes crash reproducers under
# WORK_DIR/artifacts, both in the build tree, so CI never writes into the source tree.
# Usage: cmake -DHARNESS=... -DCORPUS=... -DWORK_DIR=... -DRUNS=N -P run_fuzzer.cmake
foreach(var HARNESS CORPUS WORK_DIR RUNS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzzer.cmake: ${var} is not set")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus ${WORK_DIR}/artifacts)
file(GLOB seeds LIST_DIRECTORIES false ${CORPUS}/*)
if(NOT seeds)
  message(FATAL_ERROR "run_fuzzer.cmake: no seed files in ${CORPUS}")
endif()
list(SORT seeds)
list(JOIN seeds "," seed_inputs)
find_program(SETARCH setarch)
set(no_aslr)
if(SETARCH)
  execute_process(COMMAND ${SETARCH} -R true RESULT_VARIABLE setarch_rc OUTPUT_QUIET ERROR_QUIET)
  if(setarch_rc EQUAL 0)
    set(no_aslr ${SETARCH} -R)
  endif()
endif()
if(NOT no_aslr)
  message(WARNING "run_fuzzer.cmake: setarch -R is not available; the run may differ by machine")
endif()
execute_process(
  COMMAND ${no_aslr} ${HARNESS} -runs=${RUNS} -seed=1 -reload=0 -use_cmp=0 -print_final_stats=1
    -seed_inputs=${seed_inputs} -artifact_prefix=${WORK_DIR}/artifacts/ ${WORK_DIR}/corpus
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc
  ERROR_VARIABLE log)
message("${log}")
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK_DIR}/artifacts/*)
  message(FATAL_ERROR "${HARNESS} failed (exit ${rc}); reproducers: ${artifacts}")
endif()
# One line to compare between machines: the same commit must print the same figures.
file(GLOB found LIST_DIRECTORIES false ${WORK_DIR}/corpus/*)
list(LENGTH found found_count)
string(REGEX MATCH "#[0-9]+[ \t]+DONE[^\n]*corp: [0-9]+/[0-9]+[bKM]+" done "${log}")
string(REGEX REPLACE "[ \t]+" " " done "${done}")
get_filename_component(harness_name ${HARNESS} NAME)
message(STATUS "fuzz figures: ${harness_name} ${done}, ${found_count} inputs added")
