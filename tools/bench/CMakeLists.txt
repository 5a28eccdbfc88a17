# tools/bench - layered_bench: icetCompositeLayeredImage against the classic
# icetCompositeImage (doc/layered.md, "Performance").  Not installed.
add_executable(layered_bench layered_bench.c)
target_compile_options(layered_bench PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(layered_bench PRIVATE IceTMPI IceTCore)
