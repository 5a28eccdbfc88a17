# tests/bench - benchmark programs.  Not CTest tests: timings never decide
# pass or fail.  scripts/bench-classic.sh builds Release and runs them.
# Their strategy names are the main job's (apps/strategy_names.h).

add_executable(bench_classic bench_classic.c)
target_compile_options(bench_classic PRIVATE ${ICET_WARNING_FLAGS})
target_include_directories(bench_classic PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(bench_classic PRIVATE IceTMPI IceTCore m)

# icetCompositeLayeredImage against the classic icetCompositeImage
# (doc/layered.md, "Performance").
add_executable(layered_bench layered_bench.c)
target_compile_options(layered_bench PRIVATE ${ICET_WARNING_FLAGS})
target_include_directories(layered_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(layered_bench PRIVATE IceTMPI IceTCore m)

# The scene's layered images composited against the classic baseline over
# an orbit, late and early blending (doc/benchmarks.md,
# scripts/bench-layered.sh).  Needs the scene library (apps/scene), which
# the top-level CMakeLists.txt adds first; counts bytes per round with the
# counting communicator of tests/smpi (count_comm.c, compiled in as is),
# and the fragments sent with fragment_comm.c.
if(TARGET icetScene)
  add_executable(layered_timing layered_timing.c timing_options.c timing_scene.c
                 fragment_comm.c ${PROJECT_SOURCE_DIR}/tests/smpi/count_comm.c)
  target_compile_options(layered_timing PRIVATE ${ICET_WARNING_FLAGS})
  target_include_directories(layered_timing PRIVATE ${PROJECT_SOURCE_DIR}/apps
                             ${PROJECT_SOURCE_DIR}/tests/smpi)
  target_link_libraries(layered_timing PRIVATE IceTMPI IceTCore icetScene m)
else()
  message(STATUS "layered_timing not built: it needs the scene library (icetScene)")
endif()
