# tests/smpi - the library on SimGrid's SMPI (doc/scale.md).
#
# One CTest test, smpi.composite.np16: tests/smpi/run-test.sh builds the
# library and scale_bench with smpicc as static libraries in its own build
# tree (tests/smpi/sim, a project of its own: this build's compiler and
# shared libraries cannot be used under smpirun), then composites a small
# image at 16 simulated ranks, classic and layered with every single-image
# strategy, every pixel checked against the serial reference in double.
# Skipped (exit 77) when smpicc or smpirun is not installed (Debian:
# libsimgrid-dev).  The simulation itself, at 16 to 256 ranks, is
# scripts/scale-sim.sh.
find_program(ICET_BASH bash)
if(NOT ICET_BASH)
  message(STATUS "tests/smpi: no bash; the smpi test is left out")
  return()
endif()
add_test(NAME smpi.composite.np16
  COMMAND ${ICET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run-test.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
# The sub-build compiles the library once more (about a minute on 2 cores).
set_tests_properties(smpi.composite.np16 PROPERTIES
  LABELS smpi SKIP_RETURN_CODE 77 TIMEOUT 900 PROCESSORS 2)
