# A minimal application of an installed IceT, the way IceT 2.2's users
# write it: find_package, ICET_INCLUDE_DIRS, link the IceTMPI target.
cmake_minimum_required(VERSION 3.20)
project(IceTConsumer LANGUAGES C)

find_package(IceT 2.2 REQUIRED)

foreach(check
    "ICET_VERSION|2.2.0" "ICET_CORE_LIBS|IceTCore" "ICET_MPI_LIBS|IceTMPI"
    "ICET_USE_MPI|ON")
  string(REPLACE "|" ";" check "${check}")
  list(GET check 0 var)
  list(GET check 1 expected)
  if(NOT "${${var}}" STREQUAL "${expected}")
    message(FATAL_ERROR "IceTConfig.cmake: ${var} is \"${${var}}\", expected \"${expected}\"")
  endif()
endforeach()
foreach(var ICET_INCLUDE_DIRS ICET_MPIRUN_EXE ICET_MPI_MAX_NUMPROCS)
  if(NOT ${var})
    message(FATAL_ERROR "IceTConfig.cmake does not set ${var}")
  endif()
endforeach()
find_file(consumer_icet_h IceT.h PATHS ${ICET_INCLUDE_DIRS} NO_DEFAULT_PATH)
find_file(consumer_config_h IceTConfig.h PATHS ${ICET_INCLUDE_DIRS} NO_DEFAULT_PATH)
if(NOT consumer_icet_h OR NOT consumer_config_h)
  message(FATAL_ERROR "ICET_INCLUDE_DIRS (${ICET_INCLUDE_DIRS}) lacks IceT.h or IceTConfig.h")
endif()

include_directories(${ICET_INCLUDE_DIRS})
add_executable(icet_consumer main.c)
# IceTMPI brings IceTCore and MPI::MPI_C along.
target_link_libraries(icet_consumer IceTMPI)
