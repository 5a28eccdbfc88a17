# tests/smpi/sim - the simulation build: the IceT library from this source
# tree as STATIC libraries (shared ones defeat SMPI's per-rank
# privatization of globals: ranks would share the library's file-scope
# state) and scale_bench, compiled with SimGrid's smpicc.  A project of its
# own, configured by scripts/scale-sim.sh and by the smpi CTest test
# (tests/smpi/run-test.sh), never by the IceT build itself:
#
#   cmake -S tests/smpi/sim -B build/smpi -DCMAKE_C_COMPILER=smpicc \
#         -DMPI_C_COMPILER=smpicc -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/smpi --target scale_bench
#
# With CMAKE_C_COMPILER=mpicc (and MPI_C_COMPILER=mpicc) the same project
# builds scale_bench for a real mpiexec (the calibration runs).
cmake_minimum_required(VERSION 3.20)
project(IceTSmpiScale LANGUAGES C)

get_filename_component(ICET_TREE ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)

set(BUILD_SHARED_LIBS OFF CACHE BOOL "static: SMPI privatizes globals per rank" FORCE)
set(ICET_BUILD_TESTING OFF CACHE BOOL "" FORCE)
set(ICET_BUILD_MAINJOB OFF CACHE BOOL "" FORCE)
add_subdirectory(${ICET_TREE} icet)

# The scene library's block dealing and orbit camera (plain C, no
# dependencies); the scene moved from tests/scene to apps/scene.
if(EXISTS ${ICET_TREE}/apps/scene/decomposition.c)
  set(SCENE_DIR ${ICET_TREE}/apps/scene)
else()
  set(SCENE_DIR ${ICET_TREE}/tests/scene)
endif()

set(SMPI_DIR ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(scale_bench
  ${SMPI_DIR}/scale_bench.c ${SMPI_DIR}/workload.c ${SMPI_DIR}/count_comm.c
  ${SCENE_DIR}/decomposition.c ${SCENE_DIR}/camera.c)
target_include_directories(scale_bench PRIVATE ${SMPI_DIR} ${SCENE_DIR})
target_compile_options(scale_bench PRIVATE -Wall -Wextra)
target_link_libraries(scale_bench PRIVATE IceTMPI IceTCore m)
set_target_properties(scale_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
