# A project that embeds iseam the way engines vendor libraries:
# add_subdirectory() of the source tree, in either mode of ISEAM_WITH_IO
# (tests/install/test_subproject.sh configures it both ways).
cmake_minimum_required(VERSION 3.16)
project(iseam_subproject C CXX)
set(ISEAM_SOURCE_DIR "" CACHE PATH "the iseam source tree")
set(ISEAM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(ISEAM_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
add_subdirectory(${ISEAM_SOURCE_DIR} iseam)
add_executable(embedder embedder.c ${ISEAM_SOURCE_DIR}/examples/common/models.c)
target_include_directories(embedder PRIVATE ${ISEAM_SOURCE_DIR}/examples/common)
target_link_libraries(embedder PRIVATE iseam::iseam m)
