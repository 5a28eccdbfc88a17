# harness_failcheck.cmake - runs the driver's deliberately failing test and
# checks that the failure is reported in the closing line and the exit code.
# Usage: cmake -DCOMMAND=<mpiexec;...;icetTests;th_failing_selftest> -P ...
execute_process(COMMAND ${COMMAND}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(rc EQUAL 0)
  message(FATAL_ERROR "icetTests exited with 0 although the test failed")
endif()
if(NOT out MATCHES "(^|\n)1 passed, 2 failed\n")
  message(FATAL_ERROR "closing line \"1 passed, 2 failed\" missing")
endif()
if(NOT out MATCHES "IceT context left current on 2")
  message(FATAL_ERROR "the context left current was not reported")
endif()
