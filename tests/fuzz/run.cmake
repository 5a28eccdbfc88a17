# run.cmake - fuzz.receive: seeds, regressions, then a bounded fuzz run.
#   cmake -DLAUNCH="mpiexec|-n|1|..." -DFUZZER=... -DWORK=... \
#         -DREGRESSIONS=... -DSECONDS=60 -P run.cmake
string(REPLACE "|" ";" LAUNCH "${LAUNCH}")
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/seeds ${WORK}/corpus ${WORK}/crashes)

set(ENV{ICET_FUZZ_SEEDS} ${WORK}/seeds)
execute_process(COMMAND ${LAUNCH} ${FUZZER} RESULT_VARIABLE rc)
unset(ENV{ICET_FUZZ_SEEDS})
file(GLOB seeds ${WORK}/seeds/*)
list(LENGTH seeds num_seeds)
if(NOT rc EQUAL 0 OR num_seeds LESS 12)
  message(FATAL_ERROR "fuzz.receive: the seed corpus was not written"
                      " (exit ${rc}, ${num_seeds} seeds)")
endif()

# Every input that once crashed, once.
file(GLOB regressions ${REGRESSIONS}/*)
list(FILTER regressions EXCLUDE REGEX "/README$")
if(regressions)
  execute_process(COMMAND ${LAUNCH} ${FUZZER} ${regressions}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fuzz.receive: a saved regression fails again")
  endif()
endif()

execute_process(COMMAND ${LAUNCH} ${FUZZER}
                  -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=4096
                  -print_final_stats=1 -artifact_prefix=${WORK}/crashes/
                  ${WORK}/corpus ${WORK}/seeds
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB crashes ${WORK}/crashes/*)
  message(FATAL_ERROR "fuzz.receive: the fuzzer failed (exit ${rc});"
                      " inputs: ${crashes}")
endif()
message(STATUS "fuzz.receive: ${SECONDS} s without a finding")
