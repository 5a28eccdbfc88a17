# tests/conformance - the headers against IceT 2.2's interface.
#
#   conformance          constants, typedefs, layouts, prototypes (compile
#                        time, -Werror) and IceTConfig.h values (run time)
#   conformance.symbols  every function the headers declare is exported by
#                        libIceTCore / libIceTMPI, and covered by the
#                        generated checks (else rerun scripts/gen_conformance.py)

file(GLOB conf_generated CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/generated/protos_*.c)
add_executable(icetConformance conformance.c ${conf_generated})
target_include_directories(icetConformance PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icetConformance PRIVATE IceTMPI IceTCore)
target_compile_options(icetConformance PRIVATE
  ${ICET_WARNING_FLAGS} -Wpedantic -Werror)
if(BUILD_SHARED_LIBS)
  set(conf_shared 1)
else()
  set(conf_shared 0)
endif()
target_compile_definitions(icetConformance PRIVATE
  CONF_EXPECT_MAGIC_K=${ICET_MAGIC_K}
  CONF_EXPECT_MAX_IMAGE_SPLIT=${ICET_MAX_IMAGE_SPLIT}
  CONF_EXPECT_SHARED=${conf_shared}
  CONF_LAYER_COUNT_T=${ICET_LAYER_COUNT_T})

add_test(NAME conformance COMMAND icetConformance)
set_tests_properties(conformance PROPERTIES
  FAIL_REGULAR_EXPRESSION "MISMATCH"
  LABELS conformance TIMEOUT 60)

add_test(NAME conformance.symbols
  COMMAND ${CMAKE_COMMAND}
    -DNM=${CMAKE_NM}
    -DHEADER_DIR=${PROJECT_SOURCE_DIR}/src/include
    -DCOVERED=${CMAKE_CURRENT_SOURCE_DIR}/generated/covered_functions.txt
    "-DLIBRARIES=$<TARGET_FILE:IceTCore>;$<TARGET_FILE:IceTMPI>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
set_tests_properties(conformance.symbols PROPERTIES
  LABELS conformance TIMEOUT 60)
