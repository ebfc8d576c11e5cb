# poresph::medium: the particle set, the medium.vdb reader/writer and the lattice stencil: the
# contract that geom (which writes media) and the solver (which reads them) both link. Its headers
# are its own include folder, so a program linking only poresph::medium sees no solver header.
add_library(poresph_medium src/medium_file.cpp src/lattice_box.cpp src/mask_particles.cpp src/output_file.cpp)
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
