# IceTTestCommand.cmake - how the tests outside tests/CMakeLists.txt start
# MPI programs: the same mpiexec and MPIEXEC_PREFLAGS (tests/CMakeLists.txt
# adds the Open MPI flags to the cache) as the harness tests.

foreach(v PREFLAGS POSTFLAGS)
  string(REPLACE ";" " " icet_flags "${MPIEXEC_${v}}")
  separate_arguments(ICET_TEST_MPIEXEC_${v} UNIX_COMMAND "${icet_flags}")
endforeach()
if(MPIEXEC_NUMPROC_FLAG)
  set(ICET_TEST_NUMPROC_FLAG ${MPIEXEC_NUMPROC_FLAG})
else()
  set(ICET_TEST_NUMPROC_FLAG -n)
endif()

# <out> = mpiexec -n <np> <preflags>; the executable and its arguments follow.
function(icet_test_mpiexec out np)
  set(${out} ${MPIEXEC_EXECUTABLE} ${ICET_TEST_NUMPROC_FLAG} ${np}
      ${ICET_TEST_MPIEXEC_PREFLAGS} PARENT_SCOPE)
endfunction()

include(IceTTestEnvironment)
