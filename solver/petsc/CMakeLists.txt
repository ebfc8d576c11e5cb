# poresph::petsc: the steady and tensor linear solves on PETSc over MPI ranks (configure with
# -DPORESPH_WITH_PETSC=ON). Links the solver; the solver never links MPI or PETSc.
add_library(poresph_petsc src/session.cpp src/petsc_solver.cpp)
add_library(poresph::petsc ALIAS poresph_petsc)
set_target_properties(poresph_petsc PROPERTIES EXPORT_NAME petsc)
target_include_directories(poresph_petsc
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_link_libraries(poresph_petsc
  PUBLIC poresph_solver
  PRIVATE PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen OpenMP::OpenMP_CXX)
install(TARGETS poresph_petsc
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
