# Two targets:
#  poresph::medium  the particle set and the medium.vdb reader/writer: the contract both halves link.
#  poresph::solver  SPH diffusion, profiles, the tau fit, the steady estimate. Never links geom or CGAL.

add_library(poresph_medium src/medium/medium_file.cpp src/medium/mask_particles.cpp)
add_library(poresph::medium ALIAS poresph_medium)
set_target_properties(poresph_medium PROPERTIES EXPORT_NAME medium)
target_include_directories(poresph_medium PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(poresph_medium PRIVATE OpenVDB::openvdb)
install(TARGETS poresph_medium EXPORT poresphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/poresph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

file(GLOB solver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(poresph_solver ${solver_sources})
add_library(poresph::solver ALIAS poresph_solver)
set_target_properties(poresph_solver PROPERTIES EXPORT_NAME solver)
target_link_libraries(poresph_solver
  PUBLIC poresph_medium
  PRIVATE Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX)

install(TARGETS poresph_solver EXPORT poresphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
