# tests/bench - benchmark programs.  Not CTest tests: timings never decide
# pass or fail.  scripts/bench-classic.sh builds Release and runs them.

add_executable(bench_classic bench_classic.c)
target_compile_options(bench_classic PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(bench_classic PRIVATE IceTMPI IceTCore m)

# icetCompositeLayeredImage against the classic icetCompositeImage
# (doc/layered.md, "Performance").
add_executable(layered_bench layered_bench.c)
target_compile_options(layered_bench PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(layered_bench PRIVATE IceTMPI IceTCore m)
