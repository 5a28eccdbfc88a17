# tests/fuzz/CMakeLists.txt - the libFuzzer target of the receive path
# (fuzz_receive.c), built in sanitized clang builds (ICET_SANITIZE with
# clang), and the CTest test fuzz.receive: it writes the seed corpus, runs
# the saved regressions once, then fuzzes for ICET_FUZZ_SECONDS.

set(ICET_FUZZ_SECONDS 60 CACHE STRING
  "Seconds fuzz.receive fuzzes the receive path (sanitized clang builds)")
mark_as_advanced(ICET_FUZZ_SECONDS)

add_executable(icetFuzzReceive fuzz_receive.c)
target_include_directories(icetFuzzReceive PRIVATE
  ${PROJECT_SOURCE_DIR}/src/ice-t)
target_compile_options(icetFuzzReceive PRIVATE ${ICET_WARNING_FLAGS}
  -fsanitize=fuzzer)
target_link_options(icetFuzzReceive PRIVATE -fsanitize=fuzzer)
target_link_libraries(icetFuzzReceive PRIVATE IceTMPI IceTCore MPI::MPI_C)

icet_test_mpiexec(icet_fuzz_launch 1)
# One argument through the command line: run.cmake splits it again.
string(REPLACE ";" "|" icet_fuzz_launch "${icet_fuzz_launch}")
add_test(NAME fuzz.receive
  COMMAND ${CMAKE_COMMAND}
    "-DLAUNCH=${icet_fuzz_launch}"
    -DFUZZER=$<TARGET_FILE:icetFuzzReceive>
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz-work
    -DREGRESSIONS=${CMAKE_CURRENT_SOURCE_DIR}/regressions
    -DSECONDS=${ICET_FUZZ_SECONDS}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(fuzz.receive PROPERTIES
  TIMEOUT 600 LABELS fuzz)
