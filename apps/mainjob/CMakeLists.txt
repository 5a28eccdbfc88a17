# apps/mainjob - the project's main job (doc/mainjob.md):
# `scripts/main-job.sh` builds the target `mainjob` and runs it on 4 ranks.
# Every rank ray-casts its non-convex share of a volume (apps/scene) into
# a layered image with entry and exit depths; IceT composites it layered
# (late blending, depth FLOAT, and early blending, DEPTH_FLOAT_INTERVAL)
# and classic; rank 0 compares each with a single-rank ground truth and
# writes EXR/PNG pictures and a report.

# The scene library (apps/scene) is added by the top-level CMakeLists.txt.
if(NOT TARGET icetScene)
  message(WARNING "The main job (target mainjob) is not built: it needs the scene library"
                  " (OpenEXR, libpng, threads).")
  return()
endif()

add_executable(mainjob mainjob.c options.c composite.c report.c)
target_compile_definitions(mainjob PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(mainjob PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(mainjob PRIVATE icetScene IceTMPI IceTCore MPI::MPI_C m)

if(COMMAND icet_test_mpiexec)
  # Small runs (seconds).  Each ends with "mainjob: ok" only if the layered
  # composites (late and early unless -blend picks one) are within their
  # rounding bounds of the ground truth and early blending left no more
  # fragments to the last stage than late blending;
  # -check-classic also requires the classic error to be ten times the
  # layered one (largest and RMSE) and above that bound; -check-deep reads
  # every deep EXR back and compares it with the render, sample for sample.
  set(mj_small -s 160x120 -volume 64 -blocks 4 -frames 2 -check-classic -check-deep)
  set(mj_dir ${CMAKE_CURRENT_BINARY_DIR})
  icet_test_mpiexec(mj_np4 4)
  icet_test_mpiexec(mj_np2 2)
  add_test(NAME mainjob.small.np4
    COMMAND ${mj_np4} $<TARGET_FILE:mainjob> ${mj_small} -q
            -save-render ${mj_dir}/renders -o ${mj_dir}/out-small ${ICET_TEST_MPIEXEC_POSTFLAGS})
  # The renders again, composited in bytes by another single-image strategy.
  add_test(NAME mainjob.reload.np4
    COMMAND ${mj_np4} $<TARGET_FILE:mainjob> ${mj_small} -q -f ubyte -i radixk -write none
            -load-render ${mj_dir}/renders -o ${mj_dir}/out-reload ${ICET_TEST_MPIEXEC_POSTFLAGS})
  add_test(NAME mainjob.random.np2
    COMMAND ${mj_np2} $<TARGET_FILE:mainjob> -s 128x96 -volume 48 -blocks 3 -assign random
            -i bswap -q -write final -o ${mj_dir}/out-np2 ${ICET_TEST_MPIEXEC_POSTFLAGS})
  # Early blending alone, on convex slabs (most fragments meet across ranks).
  add_test(NAME mainjob.early.np2
    COMMAND ${mj_np2} $<TARGET_FILE:mainjob> -s 128x96 -volume 48 -blocks 3 -assign slabs
            -blend early -q -write none -o ${mj_dir}/out-early ${ICET_TEST_MPIEXEC_POSTFLAGS})
  set_tests_properties(mainjob.small.np4 PROPERTIES FIXTURES_SETUP mainjob_renders)
  set_tests_properties(mainjob.reload.np4 PROPERTIES FIXTURES_REQUIRED mainjob_renders)
  set_tests_properties(mainjob.small.np4 mainjob.reload.np4 PROPERTIES
    LABELS "mainjob;np4" PROCESSORS 4)
  set_tests_properties(mainjob.random.np2 mainjob.early.np2 PROPERTIES
    LABELS "mainjob;np2" PROCESSORS 2)
  set_tests_properties(mainjob.small.np4 mainjob.reload.np4 mainjob.random.np2 mainjob.early.np2
    PROPERTIES
    TIMEOUT 120 PASS_REGULAR_EXPRESSION "mainjob: ok" FAIL_REGULAR_EXPRESSION "FAILED|ERROR")

  # Standard tools read the deep files (Debian's openexr package): samples
  # are volumes, Z and ZBack.
  find_program(EXRHEADER_EXECUTABLE exrheader)
  if(EXRHEADER_EXECUTABLE)
    add_test(NAME mainjob.exrheader
      COMMAND ${EXRHEADER_EXECUTABLE} ${mj_dir}/out-small/rank1_layers_f001.exr)
    set_tests_properties(mainjob.exrheader PROPERTIES
      FIXTURES_REQUIRED mainjob_renders LABELS "mainjob" TIMEOUT 30
      PASS_REGULAR_EXPRESSION
        "A, 32-bit floating-point.*Z, 32-bit floating-point.*ZBack, 32-bit floating-point.*deepscanline")
  endif()
endif()
