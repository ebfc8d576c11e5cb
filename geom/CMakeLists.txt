# poresph::geom makes media: DEM sphere packs, Monte-Carlo plate media, in-line arrays,
# voxelisation, flood fill and particle emission. Depends on poresph::medium, never on the solver.
find_package(CGAL REQUIRED)
find_package(TIFF 4.5 REQUIRED)  # TIFFOpenExt: per-file message handlers

file(GLOB geom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(poresph_geom ${geom_sources})
add_library(poresph::geom ALIAS poresph_geom)
set_target_properties(poresph_geom PROPERTIES EXPORT_NAME geom)
target_include_directories(poresph_geom PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(poresph_geom
  PUBLIC poresph_medium
  PRIVATE OpenVDB::openvdb CGAL::CGAL Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX TIFF::TIFF)

install(TARGETS poresph_geom EXPORT poresphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/poresph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
