# tests/consumer - installs this build into a scratch prefix, then
# configures, builds and runs tests/consumer/app against it (and against
# the build tree) under mpiexec (run_consumer.cmake); and checks that a
# build configured without MPIEXEC_PREFLAGS hands consumers no mpiexec
# flags while its tests keep theirs (check_preflags.cmake).

icet_test_mpiexec(consumer_mpiexec 2)
string(REPLACE ";" "|" consumer_mpiexec "${consumer_mpiexec}")
string(REPLACE ";" "|" consumer_flags "${ICET_SANITIZE_FLAGS}")
string(REPLACE ";" "|" consumer_user_preflags "${MPIEXEC_PREFLAGS}")
add_test(NAME consumer
  COMMAND ${CMAKE_COMMAND}
    -DICET_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DICET_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DAPP_DIR=${CMAKE_CURRENT_SOURCE_DIR}/app
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DBUILD_TYPE=$<CONFIG>
    -DSANITIZE_FLAGS=${consumer_flags}
    -DMPIEXEC=${consumer_mpiexec}
    "-DUSER_PREFLAGS=${consumer_user_preflags}"
    -DOBJDUMP=${CMAKE_OBJDUMP}
    -DSHARED=${BUILD_SHARED_LIBS}
    -DUSE_MPI=${ICET_USE_MPI}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer PROPERTIES
  LABELS consumer TIMEOUT 300 PROCESSORS 2)

add_test(NAME consumer.preflags
  COMMAND ${CMAKE_COMMAND}
    -DICET_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/preflags-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DMPI_C_COMPILER=${MPI_C_COMPILER}
    -DMPIEXEC_EXECUTABLE=${MPIEXEC_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_preflags.cmake)
set_tests_properties(consumer.preflags PROPERTIES
  LABELS consumer TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAILED")
