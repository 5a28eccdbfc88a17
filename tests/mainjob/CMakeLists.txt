# tests/mainjob - the project's main job: `scripts/main-job.sh` builds the
# target `mainjob` and runs it on 4 ranks.  Classic half: each rank
# ray-casts its piece of a procedural scene, IceT composites it in
# Z_BUFFER and in ordered BLEND mode, rank 0 checks both against a serial
# render and writes PNG pictures.  The tests assert those checks.

find_package(PNG)
if(NOT PNG_FOUND)
  message(WARNING "libpng not found: the main job (target mainjob) is not built.")
  return()
endif()

add_executable(mainjob mainjob.c scene.c png_write.c)
target_compile_options(mainjob PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(mainjob PRIVATE IceTMPI IceTCore PNG::PNG m)

if(COMMAND icet_test_mpiexec)
  icet_test_mpiexec(mainjob_mpiexec 4)
  # The default run (what scripts/main-job.sh does), and a smaller float one.
  add_test(NAME mainjob.np4
    COMMAND ${mainjob_mpiexec} $<TARGET_FILE:mainjob>
            -o ${CMAKE_CURRENT_BINARY_DIR}/out ${ICET_TEST_MPIEXEC_POSTFLAGS})
  add_test(NAME mainjob.float.np4
    COMMAND ${mainjob_mpiexec} $<TARGET_FILE:mainjob>
            -f float -s 200x150 -i radixk
            -o ${CMAKE_CURRENT_BINARY_DIR}/out-float ${ICET_TEST_MPIEXEC_POSTFLAGS})
  set_tests_properties(mainjob.np4 mainjob.float.np4 PROPERTIES
    LABELS "mainjob;np4" PROCESSORS 4 TIMEOUT 60
    PASS_REGULAR_EXPRESSION "mainjob: ok"
    FAIL_REGULAR_EXPRESSION "FAILED|ERROR")
endif()
