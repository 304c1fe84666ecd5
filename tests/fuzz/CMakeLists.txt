# libFuzzer harnesses (tests/fuzz/README.md): configured with clang and
# -DISEAM_FUZZ=ON, which instruments the whole build (the top-level
# CMakeLists.txt adds the flags). scripts/test builds them into build-fuzz/
# and runs each over its seed corpus plus a few thousand inputs;
# benchmarks/fuzz.sh runs each for a million.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ISEAM_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
foreach(name mesh_read stitch_map_load build apply)
  add_executable(fuzz_${name} fuzz_${name}.c)
  target_link_libraries(fuzz_${name} PRIVATE iseam_objects)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES LINKER_LANGUAGE CXX)
endforeach()
