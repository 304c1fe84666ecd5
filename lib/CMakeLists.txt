add_library(iseam SHARED
  api.cpp
  error.cpp
  geometry.cpp
  input.cpp
  transitions.cpp
  texels.cpp
  classes.cpp
  coalesce.cpp
  pack.cpp
  stitch_map.cpp
  build_stitch_map.cpp
  atlas.cpp
  sampler.cpp
  seam_metric.cpp
  runtime/reference.cpp
  io/mesh_io.cpp
  io/image_io.cpp
)
add_library(iseam::iseam ALIAS iseam)
target_include_directories(iseam
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(iseam PRIVATE ISEAM_BUILDING)
target_compile_options(iseam PRIVATE ${ISEAM_WARNING_FLAGS})
set_target_properties(iseam PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(iseam PRIVATE OpenMeshCore PkgConfig::OIIO ZLIB::ZLIB)

include(GNUInstallDirs)
install(TARGETS iseam EXPORT iseamTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/iseam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT iseamTargets NAMESPACE iseam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iseam)
file(WRITE ${CMAKE_BINARY_DIR}/iseamConfig.cmake "include(\${CMAKE_CURRENT_LIST_DIR}/iseamTargets.cmake)\n")
install(FILES ${CMAKE_BINARY_DIR}/iseamConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iseam)
configure_file(${PROJECT_SOURCE_DIR}/cmake/iseam.pc.in ${CMAKE_BINARY_DIR}/iseam.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/iseam.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
