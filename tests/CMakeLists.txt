# cmocka for every C and C++ test below.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Runtime tests
# Crafted maps and random images, shared by the runtime tests.
add_library(iseam_crafted STATIC support/crafted.c)
target_include_directories(iseam_crafted PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/include)
target_compile_options(iseam_crafted PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(iseam_crafted PUBLIC PkgConfig::CMOCKA)
add_executable(test_stitch_reference test_stitch_reference.c)
target_link_libraries(test_stitch_reference PRIVATE iseam::iseam PkgConfig::CMOCKA m)
add_test(NAME stitch_reference COMMAND test_stitch_reference)

# OpenCL runtime against the reference path (PoCL in CI). Exit 77 = no
# OpenCL platform here: skipped. opencl_no_device points the ICD loader
# (ocl-icd: OCL_ICD_VENDORS; Khronos loader: OCL_ICD_FILENAMES) at nothing.
find_package(OpenCL REQUIRED)
add_executable(test_opencl test_opencl.c)
target_include_directories(test_opencl PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_compile_definitions(test_opencl PRIVATE CL_TARGET_OPENCL_VERSION=120)
# The library's objects and the test-only entry points (not in libiseam.so).
target_link_libraries(test_opencl PRIVATE iseam_testing iseam_objects iseam_crafted OpenCL::OpenCL PkgConfig::CMOCKA m)
add_test(NAME opencl COMMAND test_opencl)
# Partial re-stitch against a full stitch, reference and (where a device
# exists) OpenCL.
add_executable(test_region test_region.c)
target_include_directories(test_region PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_definitions(test_region PRIVATE CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(test_region PRIVATE iseam::iseam iseam_crafted iseam_models OpenCL::OpenCL PkgConfig::CMOCKA m)
add_test(NAME region COMMAND test_region)
set_tests_properties(region PROPERTIES TIMEOUT 300)
# MIP chains: the downsample against a plain implementation, the chain against
# downsample + apply per level, OpenCL (where a device exists) bit for bit.
add_executable(test_mip_chain test_mip_chain.c)
target_compile_definitions(test_mip_chain PRIVATE CL_TARGET_OPENCL_VERSION=120)
target_compile_options(test_mip_chain PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_mip_chain PRIVATE iseam::iseam iseam_crafted OpenCL::OpenCL PkgConfig::CMOCKA m)
add_test(NAME mip_chain COMMAND test_mip_chain)
set_tests_properties(mip_chain PROPERTIES TIMEOUT 300)
set_tests_properties(opencl PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
set(ISEAM_EMPTY_ICD_DIR ${CMAKE_CURRENT_BINARY_DIR}/empty_icd_vendors)
file(MAKE_DIRECTORY ${ISEAM_EMPTY_ICD_DIR})
add_test(NAME opencl_no_device COMMAND test_opencl --no-device)
set_tests_properties(opencl_no_device PROPERTIES
  ENVIRONMENT "OCL_ICD_VENDORS=${ISEAM_EMPTY_ICD_DIR};OCL_ICD_FILENAMES=;OPENCL_VENDOR_PATH=${ISEAM_EMPTY_ICD_DIR}"
  TIMEOUT 60)
# No OpenCL loader at all: libiseam opens it at run time (lib/run/cl_loader.cpp),
# so naming a missing one must give the same NO_DEVICE path, saying so; and the
# library itself must not link one.
add_test(NAME opencl_no_loader COMMAND test_opencl --no-device)
set_tests_properties(opencl_no_loader PROPERTIES
  ENVIRONMENT "ISEAM_OPENCL_LIBRARY=${CMAKE_CURRENT_BINARY_DIR}/no-such-dir/libOpenCL.so.1" TIMEOUT 60)
# DESIGN §7b: the run half and the stitch map include nothing of the build
# half (nor of tools, io or the C API).
add_test(NAME layout_run_includes_no_build
  COMMAND sh -c "grep -rnE '#include \"(build|tools|io|api)/' lib/run lib/map && exit 1; exit 0"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME opencl_not_linked
  COMMAND sh -c "readelf -d \"$1\" | grep NEEDED | grep -i opencl && exit 1; exit 0" sh $<TARGET_FILE:iseam>)
# Python tests
# pytest over bindings/python/tests, one ctest per file, against the library and
# command-line tool of this build. The interpreter needs numpy and pytest
# (scripts/setup makes .venv with them).
set(ISEAM_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with numpy and pytest for the binding tests")
if(EXISTS "${ISEAM_PYTHON}")
  set(iseam_python_env
    "ISEAM_LIBRARY=$<TARGET_FILE:iseam>"
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/bindings/python"
    "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET iseam_cli)
    list(APPEND iseam_python_env "ISEAM_CLI=$<TARGET_FILE:iseam_cli>")
  endif()
  if(ISEAM_SANITIZE)
    # An ASan-built library loaded into an uninstrumented python needs the
    # runtime preloaded, with libstdc++ (else ASan's __cxa_throw interceptor
    # finds no real one and aborts at the first C++ exception); python's own
    # allocations are not ours to leak-check.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE iseam_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE iseam_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND iseam_python_env "LD_PRELOAD=${iseam_libasan} ${iseam_libstdcxx}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  # Globbed, so that a new test file cannot be left out of ctest by mistake.
  file(GLOB iseam_python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bindings/python/tests/test_*.py)
  foreach(file ${iseam_python_tests})
    get_filename_component(name ${file} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python_${name}
      COMMAND ${ISEAM_PYTHON} -m pytest -q -p no:cacheprovider tests/test_${name}.py
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/bindings/python)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${iseam_python_env}" TIMEOUT 300 LABELS python)
  endforeach()
else()
  message(STATUS "iseam: no Python at ${ISEAM_PYTHON} (set ISEAM_PYTHON): Python binding tests skipped")
endif()

# CLI tests
# Mesh and image files through the public API (lib/io/).
add_executable(test_io test_io.c)
target_compile_options(test_io PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_io PRIVATE iseam::iseam PkgConfig::CMOCKA m)
if(ISEAM_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_definitions(test_io PRIVATE ISEAM_TEST_SLOW_BUILD=1)  # relaxes the OBJ speed check
endif()
add_test(NAME io COMMAND test_io)
set_tests_properties(io PROPERTIES LABELS "io" TIMEOUT 60)
# MIP chains in files (iseam_image_write_mip_chain, iseam_image_read_level):
# read back through the library, OpenImageIO's ImageInput and its
# TextureSystem (what renderers read .tx files with).
if(ISEAM_WITH_IO)
  add_executable(test_mip_io test_mip_io.cpp)
  target_compile_options(test_mip_io PRIVATE ${ISEAM_WARNING_FLAGS})
  target_link_libraries(test_mip_io PRIVATE iseam::iseam PkgConfig::OIIO PkgConfig::CMOCKA)
  add_test(NAME mip_io COMMAND test_mip_io)
  set_tests_properties(mip_io PROPERTIES LABELS "io" TIMEOUT 60)
  if(ISEAM_SANITIZE)
    # OpenImageIO 2.4's TextureSystem::destroy() frees its implementation with
    # the base class's sized delete (ASan: new-delete-type-mismatch inside
    # libOpenImageIO, not in iseam); that one check is off for this test.
    set_tests_properties(mip_io PROPERTIES ENVIRONMENT_MODIFICATION
      "ASAN_OPTIONS=string_append::new_delete_type_mismatch=0")
  endif()
endif()

# Shell tests of the command-line tool (tests/cli/*.sh, fixtures written
# inline). Each bad input is its own test: non-zero exit below 128, a specific
# word on stderr, nothing left in the -o directory. Exit 77 = skipped (no oiiotool).
set(ISEAM_CLI_BAD_INPUTS
  missing_file garbage_file truncated_mesh no_uvs malformed_ply nan_position inf_uv
  non_manifold_edge non_manifold_off not_grid_preserving scale_zero atlas_too_large
  option_limits scale_beyond_max_size memory_budget allocation_failure huge_polygon
  write_failure_rolls_back corrupted_stitch_map truncated_stitch_map stitch_map_limits wrong_image_size
  levels_missing_file levels_not_integer levels_negative levels_above_max_level levels_too_few levels_too_many
  levels_split_quads_disagree levels_and_texel_density texel_density_invalid max_level_out_of_range
  levels_write_failure_rolls_back)
set(ISEAM_CLI_TESTS)
foreach(case IN LISTS ISEAM_CLI_BAD_INPUTS)
  add_test(NAME cli_bad_${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:iseam_cli> ${case})
  list(APPEND ISEAM_CLI_TESTS cli_bad_${case})
endforeach()
foreach(script usage stitch_roundtrip stitch_mip determinism levels)
  add_test(NAME cli_${script}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}.sh $<TARGET_FILE:iseam_cli>)
  list(APPEND ISEAM_CLI_TESTS cli_${script})
endforeach()
set_tests_properties(${ISEAM_CLI_TESTS} PROPERTIES LABELS "cli;io" TIMEOUT 60 SKIP_RETURN_CODE 77)
# About 50 runs of iseam and oiiotool (each ~0.4 s of start-up): more room.
set_tests_properties(cli_stitch_mip PROPERTIES TIMEOUT 180)
# Adaptive builds for three filters, stitched and checked on uint8 and float texels, and rebuilds (~15-25 s).
set_tests_properties(cli_levels PROPERTIES TIMEOUT 180)
if(ISEAM_SANITIZE)
  # Relaxes the time and memory bounds of expect_quick_failure (common.sh) and
  # skips what the sanitizers' runtime cannot run (address-space limits).
  set_tests_properties(${ISEAM_CLI_TESTS} PROPERTIES ENVIRONMENT "ISEAM_TEST_SLOW=1;ISEAM_TEST_SANITIZED=1")
elseif(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_tests_properties(${ISEAM_CLI_TESTS} PROPERTIES ENVIRONMENT "ISEAM_TEST_SLOW=1")
endif()

# Stage tests: C++ tests of lib/ internals, linked to the objects
foreach(stage geometry transitions classes coalesce_pack radix_sort tables)
  add_executable(test_${stage} test_${stage}.cpp)
  target_link_libraries(test_${stage} PRIVATE iseam_objects iseam_models PkgConfig::CMOCKA)
  target_include_directories(test_${stage} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME ${stage} COMMAND test_${stage})
endforeach()

# Oracle tests
# The generated models, the shared sampler, half floats, and the seam oracle
# (DESIGN §8). The oracle reads ../shared/gpp when present; ISEAM_TEST_QUICK=1
# trims its model list (sanitizer runs); the large models are a separate test.
add_library(iseam_oracle_support STATIC support/mesh_check.c support/ref_sampler.c)
target_include_directories(iseam_oracle_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_compile_options(iseam_oracle_support PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(iseam_oracle_support PUBLIC m)

add_executable(test_models test_models.c)
target_include_directories(test_models PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_options(test_models PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_models PRIVATE iseam_models iseam_oracle_support PkgConfig::CMOCKA m)
add_test(NAME models COMMAND test_models)

add_executable(test_int128 test_int128.cpp)
target_include_directories(test_int128 PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(test_int128 PRIVATE ${ISEAM_WARNING_FLAGS})
add_test(NAME int128 COMMAND test_int128)
set_tests_properties(int128 PROPERTIES SKIP_RETURN_CODE 77)

add_executable(test_half test_half.cpp)
target_include_directories(test_half PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/include)
target_compile_options(test_half PRIVATE ${ISEAM_WARNING_FLAGS})
add_test(NAME half COMMAND test_half)
set_tests_properties(half PROPERTIES SKIP_RETURN_CODE 77)

add_executable(test_sampler test_sampler.c)
target_compile_options(test_sampler PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_sampler PRIVATE iseam::iseam PkgConfig::CMOCKA m)
add_test(NAME sampler COMMAND test_sampler)

add_executable(test_seam_oracle test_seam_oracle.c)
target_include_directories(test_seam_oracle PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_definitions(test_seam_oracle PRIVATE ISEAM_SHARED_GPP_DIR="${PROJECT_SOURCE_DIR}/../shared/gpp"
  ISEAM_GOLDEN_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/golden_outputs.txt")
target_compile_options(test_seam_oracle PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_seam_oracle PRIVATE iseam::iseam iseam_models iseam_oracle_support PkgConfig::CMOCKA m)
add_test(NAME seam_oracle COMMAND test_seam_oracle)
set_tests_properties(seam_oracle PROPERTIES LABELS "oracle" TIMEOUT 900)
add_test(NAME seam_oracle_large COMMAND test_seam_oracle --large)
set_tests_properties(seam_oracle_large PROPERTIES LABELS "oracle;large" TIMEOUT 900)
add_test(NAME seam_oracle_mip COMMAND test_seam_oracle --mip)
set_tests_properties(seam_oracle_mip PROPERTIES LABELS "oracle" TIMEOUT 900)
add_test(NAME seam_oracle_levels COMMAND test_seam_oracle --levels)
set_tests_properties(seam_oracle_levels PROPERTIES LABELS "oracle" TIMEOUT 900)
# The oracles take most of a run: started first (a fresh build directory has
# no timings for ctest to order by), so that the short tests fill the other
# slots instead of the last oracle running alone at the end.
set_tests_properties(seam_oracle_levels PROPERTIES COST 500)
set_tests_properties(seam_oracle_large seam_oracle seam_oracle_mip PROPERTIES COST 200)
if(ISEAM_SANITIZE)
  # ASan + UBSan make the oracle 3-5x slower: the trimmed model list, and room
  # in the time limit (the levels oracle took 632 s of a fresh-clone CI run on
  # this 2-core machine while the other tests ran beside it; the limit only
  # catches a hang).
  set_tests_properties(seam_oracle seam_oracle_mip seam_oracle_levels PROPERTIES ENVIRONMENT "ISEAM_TEST_QUICK=1")
  set_tests_properties(seam_oracle seam_oracle_large seam_oracle_mip seam_oracle_levels PROPERTIES TIMEOUT 2400)
endif()

# Segment tests
# Firewall segmentation (lib/build/segment.*): C++ test of the stage, linked to the objects.
add_executable(test_segment test_segment.cpp)
target_link_libraries(test_segment PRIVATE iseam_objects iseam_models PkgConfig::CMOCKA)
target_include_directories(test_segment PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_compile_options(test_segment PRIVATE ${ISEAM_WARNING_FLAGS})
add_test(NAME segment COMMAND test_segment)
set_tests_properties(segment PROPERTIES TIMEOUT 60)

# Bake tests
# Baking into an atlas, the software renderer and the transfer between atlases
# (lib/tools/bake.*, render.*, transfer.*) through the public API; the CLI's bake
# and render commands (tests/cli/bake_render.sh).
foreach(name bake render transfer)
  add_executable(test_${name} test_${name}.c)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
  target_compile_options(test_${name} PRIVATE ${ISEAM_WARNING_FLAGS})
  target_link_libraries(test_${name} PRIVATE iseam::iseam iseam_models PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES LABELS "bake" TIMEOUT 120)
endforeach()
add_test(NAME cli_bake_render COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bake_render.sh $<TARGET_FILE:iseam_cli>)
set_tests_properties(cli_bake_render PROPERTIES LABELS "bake;cli" TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME cli_transfer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/transfer.sh $<TARGET_FILE:iseam_cli>)
set_tests_properties(cli_transfer PROPERTIES LABELS "bake;cli" TIMEOUT 120 SKIP_RETURN_CODE 77)

# Limits tests: the header's limits, the memory budget, NULL handles (issue 14)
add_executable(test_limits test_limits.c)
target_include_directories(test_limits PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_options(test_limits PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_limits PRIVATE iseam::iseam iseam_models PkgConfig::CMOCKA m)
add_test(NAME limits COMMAND test_limits)
set_tests_properties(limits PROPERTIES TIMEOUT 60)

# Concurrent builds and stitches, reference and OpenCL (also run under
# ThreadSanitizer by scripts/test).
find_package(Threads REQUIRED)
add_executable(test_concurrency test_concurrency.c)
target_include_directories(test_concurrency PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_options(test_concurrency PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_concurrency PRIVATE iseam::iseam iseam_models PkgConfig::CMOCKA Threads::Threads m)
add_test(NAME concurrency COMMAND test_concurrency)
set_tests_properties(concurrency PROPERTIES TIMEOUT 300)

# Pack tests
# The raster packer (lib/build/pack.*, DESIGN §4.7) on generated footprints: C++
# test of the stage, linked to the objects.
add_executable(test_pack test_pack.cpp)
target_link_libraries(test_pack PRIVATE iseam_objects iseam_models PkgConfig::CMOCKA)
target_include_directories(test_pack PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_compile_options(test_pack PRIVATE ${ISEAM_WARNING_FLAGS})
add_test(NAME pack COMMAND test_pack)
set_tests_properties(pack PROPERTIES TIMEOUT 60)

# An install into a temporary prefix, moved, then used by consumers through
# find_package(iseam) and pkg-config.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install PROPERTIES LABELS "install")
# add_subdirectory(iseam) from another project, with and without the file
# formats (ISEAM_WITH_IO), each running an embedder (tests/subproject).
add_test(NAME subproject COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_subproject.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(subproject PROPERTIES LABELS "install" TIMEOUT 900)
# pip install and pip wheel of bindings/python from a fresh copy of the tree
# (builds the library again: about a minute; skipped without a package index).
add_test(NAME pip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_pip.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(pip PROPERTIES LABELS "install" SKIP_RETURN_CODE 77 TIMEOUT 900)

# The build report as a struct and as JSON.
add_executable(test_report test_report.c)
target_include_directories(test_report PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_options(test_report PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_report PRIVATE iseam::iseam iseam_models PkgConfig::CMOCKA m)
add_test(NAME report COMMAND test_report)

# The allocator hook (iseam_set_allocator): a counting allocator balances over
# build, stitch and runtime; with one build thread nothing reaches the global
# operator new, which this test replaces (so it links the shared library,
# whose operator new calls the executable's definition then interposes).
add_executable(test_allocator test_allocator.cpp)
target_include_directories(test_allocator PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
target_compile_options(test_allocator PRIVATE ${ISEAM_WARNING_FLAGS})
target_link_libraries(test_allocator PRIVATE iseam::iseam iseam_models PkgConfig::CMOCKA)
add_test(NAME allocator COMMAND test_allocator)
set_tests_properties(allocator PROPERTIES TIMEOUT 300)
