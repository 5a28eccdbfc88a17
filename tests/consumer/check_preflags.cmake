# check_preflags.cmake - a user who passes no MPIEXEC_PREFLAGS gets an empty
# ICET_MPI_PREFLAGS in IceTConfig.cmake (what IceT 2.2 records), while the
# tests still get their own flags (ICET_TEST_MPIEXEC_PREFLAGS: Open MPI's
# --allow-run-as-root --oversubscribe ... with Open MPI).
#
# Configures IceT afresh in WORK_DIR with the build's compiler and MPI and
# nothing else (the package files are written at configure time, so no
# build is needed), then reads the build tree's IceTConfig.cmake, the one
# `cmake --install` copies (install/IceTConfig.cmake) and the harness's
# test commands.

cmake_policy(VERSION 3.20)

foreach(v ICET_SOURCE_DIR WORK_DIR GENERATOR C_COMPILER)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_preflags.cmake needs -D${v}=...")
  endif()
endforeach()

set(args -S ${ICET_SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_BUILD_TYPE=Release
    -DICET_BUILD_MAINJOB=OFF)
if(MPI_C_COMPILER)
  list(APPEND args -DMPI_C_COMPILER=${MPI_C_COMPILER})
endif()
if(MPIEXEC_EXECUTABLE)
  list(APPEND args -DMPIEXEC_EXECUTABLE=${MPIEXEC_EXECUTABLE})
endif()

file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAILED: configure of a fresh IceT build:\n${out}")
endif()

# The harness's flags, which must stay out of the package files.
set(test_flags --allow-run-as-root --oversubscribe mpi_yield_when_idle
    btl_vader_single_copy_mechanism)

set(failed 0)
foreach(file ${WORK_DIR}/IceTConfig.cmake ${WORK_DIR}/install/IceTConfig.cmake)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "FAILED: the configure wrote no ${file}")
  endif()
  file(STRINGS ${file} line REGEX "^set\\(ICET_MPI_PREFLAGS ")
  if(NOT line)
    message(FATAL_ERROR "FAILED: ${file} does not set ICET_MPI_PREFLAGS")
  endif()
  if(NOT line STREQUAL "set(ICET_MPI_PREFLAGS \"\")")
    message("FAILED: ${file}: ${line}, expected empty (no MPIEXEC_PREFLAGS given)")
    set(failed 1)
  endif()
  file(READ ${file} text)
  foreach(flag IN LISTS test_flags)
    string(FIND "${text}" "${flag}" pos)
    if(NOT pos EQUAL -1)
      message("FAILED: ${file} holds the tests' mpiexec flag ${flag}")
      set(failed 1)
    endif()
  endforeach()
endforeach()

# The tests keep their flags: with Open MPI every harness test that runs
# mpiexec starts with them (tests/CTestTestfile.cmake holds the commands;
# a test without MPI, such as patches.layered, needs none).
file(STRINGS ${WORK_DIR}/CMakeCache.txt is_openmpi
  REGEX "^ICET_TEST_MPIEXEC_IS_OPENMPI:INTERNAL=1$")
file(STRINGS ${WORK_DIR}/CMakeCache.txt cached
  REGEX "^ICET_TEST_MPIEXEC_PREFLAGS:")
file(STRINGS ${WORK_DIR}/CMakeCache.txt mpiexec
  REGEX "^MPIEXEC_EXECUTABLE:[A-Z]*=")
string(REGEX REPLACE "^[^=]*=" "" mpiexec "${mpiexec}")
if(NOT mpiexec)
  message(FATAL_ERROR "FAILED: the fresh build found no MPIEXEC_EXECUTABLE")
endif()
file(READ ${WORK_DIR}/tests/CTestTestfile.cmake tests_text)
string(REPLACE ";" " " tests_text "${tests_text}")   # one list item per test
string(REGEX MATCHALL "add_test\\([^\n]*" all_commands "${tests_text}")
set(commands)
foreach(cmd IN LISTS all_commands)
  string(FIND "${cmd}" "${mpiexec}" pos)
  if(NOT pos EQUAL -1)
    list(APPEND commands "${cmd}")
  endif()
endforeach()
list(LENGTH commands num_tests)
if(num_tests EQUAL 0)
  message(FATAL_ERROR "FAILED: the fresh build has no harness tests")
endif()
if(is_openmpi)
  foreach(cmd IN LISTS commands)
    foreach(flag IN LISTS test_flags)
      string(FIND "${cmd}" "${flag}" pos)
      if(pos EQUAL -1)
        message("FAILED: a test lacks ${flag}: ${cmd}")
        set(failed 1)
        break()
      endif()
    endforeach()
  endforeach()
else()
  foreach(flag IN LISTS test_flags)
    string(FIND "${tests_text}" "${flag}" pos)
    if(NOT pos EQUAL -1)
      message("FAILED: not Open MPI, yet a test passes the Open MPI flag ${flag}")
      set(failed 1)
    endif()
  endforeach()
endif()

if(failed)
  message(FATAL_ERROR "check_preflags: FAILED")
endif()
message("${cached}; ${num_tests} harness tests; IceTConfig.cmake: ICET_MPI_PREFLAGS empty")
message("check_preflags: ok")
file(REMOVE_RECURSE ${WORK_DIR})
