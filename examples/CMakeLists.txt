# The command-line tool: C99 against the public header only (DESIGN §7), so it
# is also an example of the C API; one file per command (cli/). Installed as `iseam`.
add_executable(iseam_cli cli/main.c cli/cli.c cli/build.c cli/stitch.c cli/bake.c cli/render.c cli/check.c
  cli/export.c cli/transfer.c cli/info.c)
set_target_properties(iseam_cli PROPERTIES
  OUTPUT_NAME iseam
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(iseam_cli PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(iseam_cli PRIVATE iseam::iseam)
if(UNIX)
  target_link_libraries(iseam_cli PRIVATE m)
endif()
install(TARGETS iseam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The demo (scripts/demo): the whole story on an embedded generated model.
add_library(iseam_models STATIC common/models.c)
target_include_directories(iseam_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
set_target_properties(iseam_models PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(iseam_demo demo.c)
target_compile_options(iseam_demo PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(iseam_demo PRIVATE iseam::iseam iseam_models m)

# Benchmarks (not tests): benchmarks/*.c against the public header.
add_executable(bench_build ${PROJECT_SOURCE_DIR}/benchmarks/bench_build.c)
target_link_libraries(bench_build PRIVATE iseam::iseam iseam_models m)
add_executable(bench_mip ${PROJECT_SOURCE_DIR}/benchmarks/bench_mip.c)
target_link_libraries(bench_mip PRIVATE iseam::iseam iseam_models m)
# Adaptive resolution (issue 12): uniform against random levels 0-2, and the
# stitch on the reference and OpenCL paths (device buffers when the OpenCL
# headers are found).
add_executable(bench_levels ${PROJECT_SOURCE_DIR}/benchmarks/bench_levels.c)
target_link_libraries(bench_levels PRIVATE iseam::iseam iseam_models m)
target_compile_definitions(bench_levels PRIVATE ISEAM_SHARED_GPP_DIR="${PROJECT_SOURCE_DIR}/../shared/gpp")
find_package(OpenCL QUIET)
if(OpenCL_FOUND)
  target_link_libraries(bench_levels PRIVATE OpenCL::OpenCL)
  target_compile_definitions(bench_levels PRIVATE ISEAM_BENCH_OPENCL=1)
endif()
add_executable(bench_scale ${PROJECT_SOURCE_DIR}/benchmarks/bench_scale.c)
target_link_libraries(bench_scale PRIVATE iseam::iseam iseam_models m)
target_compile_definitions(bench_scale PRIVATE ISEAM_SHARED_GPP_DIR="${PROJECT_SOURCE_DIR}/../shared/gpp")
add_executable(bench_segment ${PROJECT_SOURCE_DIR}/benchmarks/bench_segment.cpp)
target_link_libraries(bench_segment PRIVATE iseam_objects iseam_models)
target_compile_definitions(bench_segment PRIVATE ISEAM_SHARED_GPP_DIR="${PROJECT_SOURCE_DIR}/../shared/gpp")
add_executable(bench_pack ${PROJECT_SOURCE_DIR}/benchmarks/bench_pack.cpp)
target_link_libraries(bench_pack PRIVATE iseam_objects)
