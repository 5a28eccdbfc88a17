# IceTTestCommand.cmake - how every CTest test starts an MPI program:
#
#   mpiexec -n <np> ${MPIEXEC_PREFLAGS} ${ICET_TEST_MPIEXEC_PREFLAGS} <exe> <args> ${MPIEXEC_POSTFLAGS}
#
# MPIEXEC_PREFLAGS and MPIEXEC_POSTFLAGS are the user's (FindMPI's cache
# variables, empty by default); IceTConfig.cmake passes them on to
# consumers as ICET_MPI_PREFLAGS / ICET_MPI_POSTFLAGS.  The flags that only
# the tests need live in ICET_TEST_MPIEXEC_PREFLAGS and never reach an
# installed file.  Its default with Open MPI: --allow-run-as-root and
# --oversubscribe (Open MPI refuses root and more ranks than cores without
# them), --mca mpi_yield_when_idle 1 (oversubscribed ranks yield instead of
# spinning) and --mca btl_vader_single_copy_mechanism none (CMA fails
# inside containers); each only if MPIEXEC_PREFLAGS lacks it.  With any
# other MPI (MPICH's hydra) the default is empty.  A value the user sets
# stays; the default follows a change of mpiexec.
#
# Included before tests/; sets
#   ICET_TEST_MPIEXEC_PRE_ARGS   both preflag sets as a list
#   ICET_TEST_MPIEXEC_POSTFLAGS  MPIEXEC_POSTFLAGS as a list
#   ICET_TEST_NUMPROC_FLAG       MPIEXEC_NUMPROC_FLAG, or -n
#   icet_test_mpiexec(<out> <np>)  <out> = mpiexec -n <np> <pre args>

set(icet_openmpi_test_flags
  "--allow-run-as-root|--allow-run-as-root"
  "--oversubscribe|--oversubscribe"
  "mpi_yield_when_idle|--mca mpi_yield_when_idle 1"
  "btl_vader_single_copy_mechanism|--mca btl_vader_single_copy_mechanism none")

# Caches written before the flags were split had them forced into
# MPIEXEC_PREFLAGS (marked by TH_MPIEXEC_IS_OPENMPI): give the user's value back.
if(DEFINED CACHE{TH_MPIEXEC_IS_OPENMPI})
  set(icet_user "${MPIEXEC_PREFLAGS}")
  foreach(pair IN LISTS icet_openmpi_test_flags)
    string(REGEX REPLACE "^[^|]*\\|" "" flags "${pair}")
    string(REPLACE "${flags}" "" icet_user "${icet_user}")
  endforeach()
  string(REGEX REPLACE "[ ]+" " " icet_user "${icet_user}")
  string(STRIP "${icet_user}" icet_user)
  set(MPIEXEC_PREFLAGS "${icet_user}" CACHE STRING
    "These flags will be directly before the executable that is being run by mpiexec." FORCE)
  unset(TH_MPIEXEC_IS_OPENMPI CACHE)
endif()

# Which MPI runs the tests, asked once per mpiexec.
if(MPIEXEC_EXECUTABLE AND NOT ICET_TEST_MPIEXEC_CHECKED STREQUAL MPIEXEC_EXECUTABLE)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version
    OUTPUT_VARIABLE icet_version ERROR_VARIABLE icet_version
    RESULT_VARIABLE icet_rc TIMEOUT 30)
  if(icet_version MATCHES "Open MPI|OpenRTE|open-mpi")
    set(ICET_TEST_MPIEXEC_IS_OPENMPI 1 CACHE INTERNAL "mpiexec is Open MPI's")
  else()
    set(ICET_TEST_MPIEXEC_IS_OPENMPI 0 CACHE INTERNAL "mpiexec is Open MPI's")
  endif()
  set(ICET_TEST_MPIEXEC_CHECKED "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL
    "the mpiexec ICET_TEST_MPIEXEC_IS_OPENMPI describes")
endif()

set(icet_default "")
if(ICET_TEST_MPIEXEC_IS_OPENMPI)
  string(REPLACE ";" " " icet_user "${MPIEXEC_PREFLAGS}")
  foreach(pair IN LISTS icet_openmpi_test_flags)
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 key)
    list(GET pair 1 flags)
    string(FIND "${icet_user}" "${key}" pos)
    if(pos EQUAL -1)
      string(STRIP "${icet_default} ${flags}" icet_default)
    endif()
  endforeach()
endif()
set(icet_doc "mpiexec flags of the tests only, after MPIEXEC_PREFLAGS (default: Open MPI's root/oversubscribe/yield flags with Open MPI, empty otherwise); not recorded in IceTConfig.cmake")
if(NOT DEFINED ICET_TEST_MPIEXEC_PREFLAGS OR
   ICET_TEST_MPIEXEC_PREFLAGS STREQUAL "${ICET_TEST_MPIEXEC_DEFAULT}")
  set(ICET_TEST_MPIEXEC_PREFLAGS "${icet_default}" CACHE STRING "${icet_doc}" FORCE)
else()
  # The user's value stays (this only types a -D value).
  set(ICET_TEST_MPIEXEC_PREFLAGS "${icet_default}" CACHE STRING "${icet_doc}")
endif()
set(ICET_TEST_MPIEXEC_DEFAULT "${icet_default}" CACHE INTERNAL
  "the default ICET_TEST_MPIEXEC_PREFLAGS last computed")
mark_as_advanced(ICET_TEST_MPIEXEC_PREFLAGS)

# Cache strings may hold spaces or semicolons; split them into arguments.
string(REPLACE ";" " " icet_flags "${MPIEXEC_PREFLAGS} ${ICET_TEST_MPIEXEC_PREFLAGS}")
separate_arguments(ICET_TEST_MPIEXEC_PRE_ARGS UNIX_COMMAND "${icet_flags}")
string(REPLACE ";" " " icet_flags "${MPIEXEC_POSTFLAGS}")
separate_arguments(ICET_TEST_MPIEXEC_POSTFLAGS UNIX_COMMAND "${icet_flags}")
if(MPIEXEC_NUMPROC_FLAG)
  set(ICET_TEST_NUMPROC_FLAG ${MPIEXEC_NUMPROC_FLAG})
else()
  set(ICET_TEST_NUMPROC_FLAG -n)
endif()

# <out> = mpiexec -n <np> <preflags>; the executable and its arguments follow.
function(icet_test_mpiexec out np)
  set(${out} ${MPIEXEC_EXECUTABLE} ${ICET_TEST_NUMPROC_FLAG} ${np}
      ${ICET_TEST_MPIEXEC_PRE_ARGS} PARENT_SCOPE)
endfunction()

include(IceTTestEnvironment)
