# layered IceT - IceT-compatible sort-last compositing with layered images.
#
# Options and install layout follow IceT 2.2 (doc/build.md lists them), so
# parent projects that set ICET_INSTALL_* or read IceTConfig.cmake work
# unchanged.  Deliberate difference: BUILD_SHARED_LIBS defaults to ON.
cmake_minimum_required(VERSION 3.20)
project(ICET VERSION 2.2.0 LANGUAGES C)

set(ICET_MAJOR_VERSION ${PROJECT_VERSION_MAJOR})
set(ICET_MINOR_VERSION ${PROJECT_VERSION_MINOR})
set(ICET_PATCH_VERSION ${PROJECT_VERSION_PATCH})
set(ICET_VERSION ${PROJECT_VERSION})

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# A parent project or a local file may preset options before the cache.
foreach(dir ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  if(EXISTS ${dir}/LocalUserOptions.cmake)
    include(${dir}/LocalUserOptions.cmake)
  endif()
endforeach()

# ---- Options -------------------------------------------------------------
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(ICET_USE_MPI "Build the MPI communication layer (IceTMPI)" ON)
option(ICET_BUILD_TESTING "Build the IceT tests (needs ICET_USE_MPI)" ON)
mark_as_advanced(ICET_BUILD_TESTING)
option(ICET_SANITIZE
  "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ICET_WARNINGS_AS_ERRORS "Compile IceT's own sources with -Werror" OFF)
mark_as_advanced(ICET_WARNINGS_AS_ERRORS)
set(ICET_BUILD_SHARED_LIBS ${BUILD_SHARED_LIBS})

include(IceTConfigureValues)   # ICET_MAGIC_K, ICET_MAX_IMAGE_SPLIT, ICET_LAYER_COUNT_T
include(IceTSanitize)          # ICET_SANITIZE flags, before any target

# Install layout; a parent project may set these before add_subdirectory.
foreach(pair BIN:bin INCLUDE:include LIB:lib MAN:share/man)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 key)
  list(GET pair 1 default)
  if(NOT DEFINED ICET_INSTALL_${key}_DIR)
    set(ICET_INSTALL_${key}_DIR ${default})
  endif()
endforeach()
if(NOT ICET_INSTALL_EXPORT_NAME)
  set(ICET_INSTALL_EXPORT_NAME IceTTargets)
endif()

# ---- Generated IceTConfig.h -----------------------------------------------
include(CheckTypeSize)
foreach(t char short int long "long long" __int64 float double "void *")
  string(TOUPPER "${t}" T)
  string(REPLACE " " "_" T "${T}")
  string(REPLACE "*" "P" T "${T}")
  check_type_size("${t}" ICET_SIZEOF_${T})
endforeach()

configure_file(src/include/IceTConfig.h.in
  ${PROJECT_BINARY_DIR}/src/include/IceTConfig.h @ONLY)

# ---- Compiler settings ------------------------------------------------------
# <build>/lib and <build>/bin unless the user or a parent project chose;
# normal variables, so a parent's own targets stay where it puts them.
if(NOT LIBRARY_OUTPUT_PATH)
  set(LIBRARY_OUTPUT_PATH ${PROJECT_BINARY_DIR}/lib)
endif()
if(NOT EXECUTABLE_OUTPUT_PATH)
  set(EXECUTABLE_OUTPUT_PATH ${PROJECT_BINARY_DIR}/bin)
endif()

# DEBUG turns on the library's internal consistency checks.
add_compile_definitions($<$<CONFIG:Debug>:DEBUG>)

# Upstream's warning set (tests use it too).  scripts/test.sh turns on
# ICET_WARNINGS_AS_ERRORS, so CI holds the code to it.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(ICET_WARNING_FLAGS -Wall -Wno-long-long -Wextra -Wformat-security
      -Wshadow -Wunused -Wreturn-type -Wpointer-arith
      -Wdeclaration-after-statement)
  if(ICET_WARNINGS_AS_ERRORS)
    list(APPEND ICET_WARNING_FLAGS -Werror)
  endif()
endif()

# ---- Libraries -------------------------------------------------------------
file(GLOB ICET_CORE_SOURCES CONFIGURE_DEPENDS
  src/ice-t/*.c src/strategies/*.c)
add_library(IceTCore ${ICET_CORE_SOURCES})
target_include_directories(IceTCore PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/src/include>
  $<INSTALL_INTERFACE:${ICET_INSTALL_INCLUDE_DIR}>)
target_compile_options(IceTCore PRIVATE ${ICET_WARNING_FLAGS}
  ${ICET_FUZZ_COVERAGE_FLAGS})
# Every blend is one code path on every machine: no fused multiply-add
# anywhere in the core, so a file that blends needs no list entry
# (doc/layered.md, "Exactness and bitwise identity").
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(IceTCore PRIVATE -ffp-contract=off)
endif()
if(UNIX)
  target_link_libraries(IceTCore PUBLIC m)
endif()
set(ICET_LIBRARY_TARGETS IceTCore)

if(ICET_USE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_library(IceTMPI src/communication/mpi.c)
  target_compile_options(IceTMPI PRIVATE ${ICET_WARNING_FLAGS})
  target_link_libraries(IceTMPI PUBLIC IceTCore MPI::MPI_C)
  list(APPEND ICET_LIBRARY_TARGETS IceTMPI)

  # Ranks of upstream-style tests; IceTConfig.cmake passes it on.
  if(MPIEXEC_MAX_NUMPROCS)
    set(icet_np ${MPIEXEC_MAX_NUMPROCS})
  else()
    set(icet_np 2)
  endif()
  set(ICET_MPI_MAX_NUMPROCS ${icet_np} CACHE STRING
    "Number of ranks of tests that run at the machine's size")
  mark_as_advanced(ICET_MPI_MAX_NUMPROCS)
endif()

# No VERSION/SOVERSION: the SONAME is the file name, as upstream.  Installed
# libraries find each other next to themselves.
set_target_properties(${ICET_LIBRARY_TARGETS} PROPERTIES
  INSTALL_RPATH "$ORIGIN")

# ---- Tests and the application ---------------------------------------------
include(CTest)
set(icet_build_tests OFF)
if(BUILD_TESTING AND ICET_BUILD_TESTING AND ICET_USE_MPI)
  set(icet_build_tests ON)
endif()

# The application (apps/): the main job (apps/mainjob, a picture from 4
# ranks) and the benchmarks (tests/bench); they need MPI and libpng.  Not
# part of IceT as a subproject of another project.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(icet_top_level ON)
else()
  set(icet_top_level OFF)
endif()
option(ICET_BUILD_MAINJOB "Build the main job (apps/mainjob)" ${icet_top_level})

# The main job's scene (apps/scene): a static library, icetScene, that the
# main job, the scene tests (tests/t_scene*.c) and layered_timing link.
# Added first, so tests/ sees whether it could be built (it needs OpenEXR,
# libpng and threads).  Never installed.
if(ICET_USE_MPI AND (icet_build_tests OR ICET_BUILD_MAINJOB))
  add_subdirectory(apps/scene)
endif()

if(icet_build_tests)
  # The tests' mpiexec flags (ICET_TEST_MPIEXEC_PREFLAGS, kept apart from
  # the user's MPIEXEC_PREFLAGS) and icet_test_mpiexec() for every test,
  # the main job's included.
  include(IceTTestCommand)
  add_subdirectory(tests)
  add_subdirectory(tests/conformance)
  add_subdirectory(tests/consumer)
  # SimGrid's SMPI rebuilds the library with its own compiler: once, in the
  # plain build, is enough (the sanitized build's flags do not apply).
  if(NOT ICET_SANITIZE)
    add_subdirectory(tests/smpi)
  endif()
  # The receive path's fuzz target: libFuzzer comes with clang.
  if(ICET_SANITIZE AND CMAKE_C_COMPILER_ID MATCHES "Clang")
    add_subdirectory(tests/fuzz)
  endif()
endif()

if(ICET_USE_MPI AND ICET_BUILD_MAINJOB)
  add_subdirectory(apps/mainjob)
  add_subdirectory(tests/bench)
endif()

# Last, after every subdirectory.  IceTConfig.cmake records the user's
# MPIEXEC_PREFLAGS, never the tests' ICET_TEST_MPIEXEC_PREFLAGS.
include(IceTInstall)
