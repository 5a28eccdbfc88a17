# run_consumer.cmake - the install tree and the build tree of IceT work for
# an application: `cmake --install` into WORK_DIR/prefix, check the
# installed files, the SONAMEs and IceTConfigVersion.cmake, then configure,
# build and run the app against the install (CMAKE_PREFIX_PATH) and the
# build tree (IceT_DIR) under mpiexec.  Lists arrive '|'-separated.

cmake_policy(VERSION 3.20)

foreach(v ICET_SOURCE_DIR ICET_BUILD_DIR APP_DIR WORK_DIR GENERATOR C_COMPILER MPIEXEC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer.cmake needs -D${v}=...")
  endif()
endforeach()
string(REPLACE "|" ";" MPIEXEC "${MPIEXEC}")
string(REPLACE "|" " " SANITIZE_FLAGS "${SANITIZE_FLAGS}")
# The build's configuration, if it has one, for install and the app.
set(config_args)
if(BUILD_TYPE)
  set(config_args --config ${BUILD_TYPE})
endif()
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc
    OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "FAILED (${rc}): ${cmd}\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${ICET_BUILD_DIR} --prefix ${prefix}
    ${config_args})

# ---- What the install tree holds ----------------------------------------------
set(expected include/IceT.h include/IceTConfig.h include/IceTDevImage.h
    include/IceTDevState.h lib/IceTConfig.cmake lib/IceTConfigVersion.cmake
    lib/IceTTargets.cmake lib/cmake/IceT/IceTConfig.cmake)
if(USE_MPI)
  list(APPEND expected include/IceTMPI.h)
endif()
if(SHARED)
  list(APPEND expected lib/libIceTCore.so)
  if(USE_MPI)
    list(APPEND expected lib/libIceTMPI.so)
  endif()
endif()
foreach(f IN LISTS expected)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install tree lacks ${f}")
  endif()
endforeach()
file(GLOB installed_dev RELATIVE ${prefix}/include ${prefix}/include/IceTDev*.h)
file(GLOB source_dev RELATIVE ${ICET_SOURCE_DIR}/src/include
  ${ICET_SOURCE_DIR}/src/include/IceTDev*.h)
list(SORT installed_dev)
list(SORT source_dev)
if(NOT installed_dev STREQUAL source_dev)
  message(FATAL_ERROR "installed Dev headers (${installed_dev}) differ from src/include (${source_dev})")
endif()

# SONAME = file name, no version suffix (as upstream).
if(SHARED AND OBJDUMP)
  file(GLOB libs ${prefix}/lib/libIceT*.so)
  foreach(lib IN LISTS libs)
    get_filename_component(name ${lib} NAME)
    run(${OBJDUMP} -p ${lib})
    if(NOT run_output MATCHES "SONAME +${name}\n")
      message(FATAL_ERROR "${name}: SONAME is not ${name}")
    endif()
  endforeach()
endif()

# ICET_MPI_PREFLAGS is the user's MPIEXEC_PREFLAGS, nothing the tests add.
string(REPLACE "|" ";" USER_PREFLAGS "${USER_PREFLAGS}")
foreach(file ${prefix}/lib/IceTConfig.cmake ${ICET_BUILD_DIR}/IceTConfig.cmake)
  file(STRINGS ${file} line REGEX "^set\\(ICET_MPI_PREFLAGS ")
  if(NOT line STREQUAL "set(ICET_MPI_PREFLAGS \"${USER_PREFLAGS}\")")
    message(FATAL_ERROR "${file}: ${line}, expected MPIEXEC_PREFLAGS \"${USER_PREFLAGS}\"")
  endif()
endforeach()

# IceTConfigVersion.cmake: compatible with any requested version <= ours.
foreach(case "2.0|TRUE|FALSE" "2.2.0|TRUE|TRUE" "1.0|TRUE|FALSE" "2.3|FALSE|FALSE"
             "3.0|FALSE|FALSE")
  string(REPLACE "|" ";" case "${case}")
  list(GET case 0 PACKAGE_FIND_VERSION)
  list(GET case 1 want_compatible)
  list(GET case 2 want_exact)
  set(PACKAGE_VERSION_COMPATIBLE)
  set(PACKAGE_VERSION_EXACT)
  include(${prefix}/lib/IceTConfigVersion.cmake)
  set(compatible FALSE)
  set(exact FALSE)
  if(PACKAGE_VERSION_COMPATIBLE)
    set(compatible TRUE)
  endif()
  if(PACKAGE_VERSION_EXACT)
    set(exact TRUE)
  endif()
  if(NOT compatible STREQUAL want_compatible OR NOT exact STREQUAL want_exact)
    message(FATAL_ERROR "IceTConfigVersion.cmake for ${PACKAGE_FIND_VERSION}: compatible=${PACKAGE_VERSION_COMPATIBLE} exact=${PACKAGE_VERSION_EXACT}")
  endif()
endforeach()

# ---- Build and run the app ----------------------------------------------------
function(consumer label)
  set(bin ${WORK_DIR}/${label})
  run(${CMAKE_COMMAND} -S ${APP_DIR} -B ${bin} -G ${GENERATOR}
      -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      "-DCMAKE_C_FLAGS=${SANITIZE_FLAGS}"
      "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZE_FLAGS}" ${ARGN})
  run(${CMAKE_COMMAND} --build ${bin} ${config_args})
  set(app ${bin}/icet_consumer)
  if(NOT EXISTS ${app})
    message(FATAL_ERROR "${label}: the build made no icet_consumer")
  endif()
  run(${MPIEXEC} ${app})
  string(REGEX MATCHALL "consumer: rank [0-9]+: [^\n]*: ok" oks "${run_output}")
  list(LENGTH oks num_ok)
  if(NOT num_ok EQUAL 2)
    message(FATAL_ERROR "${label}: expected 2 ranks to say ok:\n${run_output}")
  endif()
  message("${label}: ${run_output}")
endfunction()

consumer(installed "-DCMAKE_PREFIX_PATH=${prefix}")
consumer(build-tree "-DIceT_DIR=${ICET_BUILD_DIR}")
message("consumer test: ok")
