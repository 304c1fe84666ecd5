# Stages compile once into an object library: the shared library exports only
# the C API (hidden visibility), and the stage tests link the objects directly.
add_library(iseam_objects OBJECT
  # shared foundations: errors, memory (the allocator hook), file writes
  error.cpp
  memory.cpp
  atomic_file.cpp
  # build/: the pipeline, one stage per file, in order (atlas.cpp runs them)
  build/geometry.cpp
  build/parallel.cpp
  build/input.cpp
  build/transitions.cpp
  build/budget.cpp
  build/segment.cpp
  build/texel_space.cpp
  build/spans.cpp
  build/texels.cpp
  build/classes.cpp
  build/coalesce.cpp
  build/footprints.cpp
  build/seams.cpp
  build/pack.cpp
  build/place.cpp
  build/build_stitch_map.cpp
  build/mip_levels.cpp
  build/levels.cpp
  build/atlas.cpp
  # map/: the stitch map and its file format, shared by both halves
  map/stitch_map.cpp
  # run/: the appliers (the OpenCL one below)
  run/reference.cpp
  run/regions.cpp
  run/downsample.cpp
  # tools/: sampler, seam metric, bake, render, transfer
  tools/sampler.cpp
  tools/seam_metric.cpp
  tools/bake.cpp
  tools/render.cpp
  tools/transfer.cpp
  # api/: the extern "C" barrier
  api/api.cpp
  api/bake_api.cpp
  api/mip_api.cpp
)
target_include_directories(iseam_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_compile_definitions(iseam_objects PRIVATE ISEAM_BUILDING)
# ISO C++17 only (issue 17: the core must build with any compiler): no
# compiler extension passes in lib/.
target_compile_options(iseam_objects PRIVATE ${ISEAM_WARNING_FLAGS}
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-pedantic-errors>)
set_target_properties(iseam_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
find_package(Threads REQUIRED)
target_link_libraries(iseam_objects PUBLIC Threads::Threads)
# File formats (lib/io/): the only code that uses third-party libraries.
if(ISEAM_WITH_IO)
  target_sources(iseam_objects PRIVATE io/mesh_io.cpp io/image_io.cpp io/gltf_io.cpp io/ply_io.cpp)
  target_link_libraries(iseam_objects PUBLIC OpenMeshCore PkgConfig::OIIO PkgConfig::TINYGLTF ZLIB::ZLIB)
else()
  target_sources(iseam_objects PRIVATE io/without_io.cpp)
endif()

# The OpenCL runtime.
# DESIGN §6: cl/*.cl are embedded as byte arrays at build time (no files to
# find at run time); the OpenCL 1.2 API only.
find_path(ISEAM_OPENCL_INCLUDE_DIR CL/cl.h DOC "the Khronos OpenCL headers (opencl-headers)")
if(NOT ISEAM_OPENCL_INCLUDE_DIR)
  message(FATAL_ERROR "iseam: no CL/cl.h: install the Khronos OpenCL headers (Debian: opencl-headers)")
endif()
include(${PROJECT_SOURCE_DIR}/cmake/EmbedCL.cmake)
set(ISEAM_CL_SOURCES ${PROJECT_SOURCE_DIR}/cl/common.cl ${PROJECT_SOURCE_DIR}/cl/stitch.cl ${PROJECT_SOURCE_DIR}/cl/mip.cl)
iseam_embed_cl(${CMAKE_CURRENT_BINARY_DIR}/cl_sources.cpp ${ISEAM_CL_SOURCES})
target_sources(iseam_objects PRIVATE
  run/cl_loader.cpp
  run/opencl.cpp
  api/runtime_api.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/cl_sources.cpp)
target_compile_definitions(iseam_objects PUBLIC CL_TARGET_OPENCL_VERSION=120)
# Headers only: the loader is opened at run time (run/cl_loader.cpp).
target_include_directories(iseam_objects PRIVATE ${ISEAM_OPENCL_INCLUDE_DIR})
target_link_libraries(iseam_objects PUBLIC ${CMAKE_DL_LIBS})
# Test-only entry points (api/testing.h), outside the shipped library.
add_library(iseam_testing STATIC api/testing.cpp)
target_link_libraries(iseam_testing PUBLIC iseam_objects)
target_include_directories(iseam_testing PRIVATE ${ISEAM_OPENCL_INCLUDE_DIR})

add_library(iseam SHARED $<TARGET_OBJECTS:iseam_objects>)
add_library(iseam::iseam ALIAS iseam)
target_include_directories(iseam PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
if(NOT SKBUILD)  # a wheel holds one file, not a chain of symlinks
  set_target_properties(iseam PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
# The objects carry no link dependencies into the shared library: name them.
target_link_libraries(iseam PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
if(ISEAM_WITH_IO)
  target_link_libraries(iseam PRIVATE OpenMeshCore PkgConfig::OIIO PkgConfig::TINYGLTF ZLIB::ZLIB)
endif()

include(GNUInstallDirs)
if(SKBUILD)
  # Into the wheel's iseam/ package, where the bindings look first.
  install(TARGETS iseam LIBRARY DESTINATION iseam RUNTIME DESTINATION iseam)
  return()
endif()
install(TARGETS iseam EXPORT iseamTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/iseam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT iseamTargets NAMESPACE iseam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iseam)
file(WRITE ${CMAKE_BINARY_DIR}/iseamConfig.cmake "include(\${CMAKE_CURRENT_LIST_DIR}/iseamTargets.cmake)\n")
install(FILES ${CMAKE_BINARY_DIR}/iseamConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iseam)
# iseam.pc finds the prefix from its own folder (${pcfiledir}), so an install
# moved or made with `cmake --install --prefix P` stays correct.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  message(FATAL_ERROR "iseam.pc needs CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_INCLUDEDIR relative to the prefix")
endif()
file(RELATIVE_PATH ISEAM_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" ISEAM_PC_TO_PREFIX "${ISEAM_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/iseam.pc.in ${CMAKE_BINARY_DIR}/iseam.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/iseam.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
