# IceTInstall.cmake - install rules and the package files that make
# find_package(IceT) work, from an install tree and from the build tree.
#
# Layout as upstream: headers in ICET_INSTALL_INCLUDE_DIR, libraries,
# IceTTargets.cmake, IceTConfig.cmake and IceTConfigVersion.cmake in
# ICET_INSTALL_LIB_DIR.  A second IceTConfig.cmake in <lib>/cmake/IceT
# forwards to the first, so CMAKE_PREFIX_PATH=<prefix> finds the package as
# well as IceT_DIR=<prefix>/<lib>.  The build tree holds its own
# IceTConfig.cmake (IceT_DIR=<build>) and <build>/lib/IceTTargets.cmake.

include(CMakePackageConfigHelpers)

file(GLOB ICET_PUBLIC_HEADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/include/IceT*.h)
if(NOT ICET_USE_MPI)
  list(REMOVE_ITEM ICET_PUBLIC_HEADERS ${PROJECT_SOURCE_DIR}/src/include/IceTMPI.h)
endif()
list(APPEND ICET_PUBLIC_HEADERS ${PROJECT_BINARY_DIR}/src/include/IceTConfig.h)

if(NOT ICET_INSTALL_NO_RUNTIME)
  install(TARGETS ${ICET_LIBRARY_TARGETS}
    EXPORT ${ICET_INSTALL_EXPORT_NAME}
    RUNTIME DESTINATION ${ICET_INSTALL_BIN_DIR} COMPONENT RuntimeLibraries
    LIBRARY DESTINATION ${ICET_INSTALL_LIB_DIR} COMPONENT RuntimeLibraries
    ARCHIVE DESTINATION ${ICET_INSTALL_LIB_DIR} COMPONENT Development)
endif()

# ---- Values IceTConfig.cmake hands to consumers ----------------------------
set(ICET_CONFIG_USE_MPI ${ICET_USE_MPI})
set(ICET_CONFIG_BUILD_SHARED_LIBS ${BUILD_SHARED_LIBS})
if(ICET_USE_MPI)
  set(ICET_CONFIG_MPI_LIBS IceTMPI)
  set(ICET_CONFIG_MPI_INCLUDE_PATH "${MPI_C_INCLUDE_DIRS}")
  set(ICET_CONFIG_MPI_LIBRARY "${MPI_C_LIBRARIES}")
  set(ICET_CONFIG_MPIRUN_EXE "${MPIEXEC_EXECUTABLE}")
  set(ICET_CONFIG_MPI_C_COMPILER "${MPI_C_COMPILER}")
  # The user's flags only; the tests' ICET_TEST_MPIEXEC_PREFLAGS stay here.
  set(ICET_CONFIG_MPI_PREFLAGS "${MPIEXEC_PREFLAGS}")
  set(ICET_CONFIG_MPI_POSTFLAGS "${MPIEXEC_POSTFLAGS}")
  set(ICET_CONFIG_MPI_MAX_NUMPROCS "${ICET_MPI_MAX_NUMPROCS}")
else()
  foreach(v MPI_LIBS MPI_INCLUDE_PATH MPI_LIBRARY MPIRUN_EXE MPI_C_COMPILER
            MPI_PREFLAGS MPI_POSTFLAGS MPI_MAX_NUMPROCS)
    set(ICET_CONFIG_${v} "")
  endforeach()
endif()

# ---- Build tree -------------------------------------------------------------
export(TARGETS ${ICET_LIBRARY_TARGETS}
  FILE ${LIBRARY_OUTPUT_PATH}/IceTTargets.cmake)
set(ICET_CONFIG_FIND_PREFIX
  "set(ICET_INCLUDE_DIRS \"${PROJECT_SOURCE_DIR}/src/include;${PROJECT_BINARY_DIR}/src/include\")")
set(ICET_CONFIG_TARGETS_FILE "${LIBRARY_OUTPUT_PATH}/IceTTargets.cmake")
configure_file(${CMAKE_CURRENT_LIST_DIR}/IceTConfig.cmake.in
  ${PROJECT_BINARY_DIR}/IceTConfig.cmake @ONLY)
# "Compatible when the package version >= the requested one."
write_basic_package_version_file(${PROJECT_BINARY_DIR}/IceTConfigVersion.cmake
  VERSION ${ICET_VERSION} COMPATIBILITY AnyNewerVersion)

# ---- Install tree --------------------------------------------------------------
if(ICET_INSTALL_NO_DEVELOPMENT)
  return()
endif()

install(FILES ${ICET_PUBLIC_HEADERS}
  DESTINATION ${ICET_INSTALL_INCLUDE_DIR} COMPONENT Development)

# Reference pages of the layered interface (doc/man).
file(GLOB icet_man_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/doc/man/*.3)
install(FILES ${icet_man_pages}
  DESTINATION ${ICET_INSTALL_MAN_DIR}/man3 COMPONENT Development)

# Only our own export set is ours to install; a parent project that gathers
# IceT's targets into its export set installs that itself.
if(ICET_INSTALL_EXPORT_NAME STREQUAL "IceTTargets" AND NOT ICET_INSTALL_NO_RUNTIME)
  install(EXPORT IceTTargets
    DESTINATION ${ICET_INSTALL_LIB_DIR} COMPONENT Development)

  # Paths relative to the config file's directory, so the tree is movable.
  if(IS_ABSOLUTE "${ICET_INSTALL_INCLUDE_DIR}")
    set(icet_include_expr "${ICET_INSTALL_INCLUDE_DIR}")
  else()
    file(RELATIVE_PATH icet_rel "/prefix/${ICET_INSTALL_LIB_DIR}"
      "/prefix/${ICET_INSTALL_INCLUDE_DIR}")
    set(icet_include_expr "\${CMAKE_CURRENT_LIST_DIR}/${icet_rel}")
  endif()
  set(ICET_CONFIG_FIND_PREFIX
    "get_filename_component(ICET_INCLUDE_DIRS \"${icet_include_expr}\" ABSOLUTE)")
  set(ICET_CONFIG_TARGETS_FILE "\${CMAKE_CURRENT_LIST_DIR}/IceTTargets.cmake")
  configure_file(${CMAKE_CURRENT_LIST_DIR}/IceTConfig.cmake.in
    ${PROJECT_BINARY_DIR}/install/IceTConfig.cmake @ONLY)

  if(IS_ABSOLUTE "${ICET_INSTALL_LIB_DIR}")
    set(icet_fwd_target "${ICET_INSTALL_LIB_DIR}/IceTConfig.cmake")
  else()
    set(icet_fwd_target "\${CMAKE_CURRENT_LIST_DIR}/../../IceTConfig.cmake")
  endif()
  file(WRITE ${PROJECT_BINARY_DIR}/install/cmake/IceTConfig.cmake
    "# Forwards to the IceTConfig.cmake of the library directory.\n"
    "include(\"${icet_fwd_target}\")\n")

  install(FILES
      ${PROJECT_BINARY_DIR}/install/IceTConfig.cmake
      ${PROJECT_BINARY_DIR}/IceTConfigVersion.cmake
    DESTINATION ${ICET_INSTALL_LIB_DIR} COMPONENT Development)
  install(FILES
      ${PROJECT_BINARY_DIR}/install/cmake/IceTConfig.cmake
      ${PROJECT_BINARY_DIR}/IceTConfigVersion.cmake
    DESTINATION ${ICET_INSTALL_LIB_DIR}/cmake/IceT COMPONENT Development)
endif()
