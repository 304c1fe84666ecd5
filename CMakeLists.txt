cmake_minimum_required(VERSION 3.16)
project(iseam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(ISEAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISEAM_BUILD_TESTS "Build the tests" ON)
option(ISEAM_WERROR "Treat warnings as errors" OFF)
option(ISEAM_BUILD_EXAMPLES "Build the command-line tool, the demo and the benchmarks" ON)
option(ISEAM_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; instruments everything)" OFF)
# OFF: libiseam without any third-party dependency (no OpenMesh, OpenImageIO,
# TinyGLTF, zlib): meshes and images pass as arrays; the file functions answer
# ISEAM_STATUS_UNSUPPORTED. The command-line tool, the demo and the tests need ON.
option(ISEAM_WITH_IO "Mesh and image files (OpenMesh, OpenImageIO, TinyGLTF, zlib)" ON)
if(NOT ISEAM_WITH_IO AND (ISEAM_BUILD_EXAMPLES OR ISEAM_BUILD_TESTS))
  message(STATUS "iseam: ISEAM_WITH_IO=OFF: the examples and tests (which read files) are not built")
  set(ISEAM_BUILD_EXAMPLES OFF)
  set(ISEAM_BUILD_TESTS OFF)
endif()
# pip (bindings/python, scikit-build-core) builds the shared library alone and
# puts it inside the Python package.
if(SKBUILD)
  set(ISEAM_BUILD_TESTS OFF)
  set(ISEAM_BUILD_EXAMPLES OFF)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

set(ISEAM_WARNING_FLAGS -Wall -Wextra -Wshadow -Wno-unused-parameter)
if(ISEAM_WERROR)
  list(APPEND ISEAM_WARNING_FLAGS -Werror)
endif()
if(ISEAM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(ISEAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Weighted stitch rows must sum in the same order, without contraction, on
# every path (DESIGN §6): no fused multiply-add behind our back.
add_compile_options(-ffp-contract=off)
# MinGW: the C99 printf family (%zu, %llu), as on every other platform.
if(MINGW)
  add_compile_definitions(__USE_MINGW_ANSI_STDIO=1)
endif()

if(ISEAM_WITH_IO)
  find_package(PkgConfig REQUIRED)
  find_package(OpenMesh REQUIRED)
  find_package(ZLIB REQUIRED)
  # DESIGN §9: OpenImageIO's CMake package needs OpenCV's headers; pkg-config does not.
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  # glTF: Debian's TinyGLTF, a shared library (its header alone declares the classes).
  pkg_check_modules(TINYGLTF REQUIRED IMPORTED_TARGET tinygltf)
endif()

add_subdirectory(lib)
if(ISEAM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ISEAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISEAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
