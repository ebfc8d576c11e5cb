# poresph::petsc: the steady and tensor linear solves on PETSc over MPI ranks (configure with
# -DPORESPH_WITH_PETSC=ON). Links the solver; the solver never links MPI or PETSc.
add_library(poresph_petsc src/session.cpp src/petsc_solver.cpp src/box_split.cpp src/split_csr.cpp src/ksp_solve.cpp
  src/box_steady.cpp src/box_tensor.cpp src/lattice_share.cpp)
add_library(poresph::petsc ALIAS poresph_petsc)
set_target_properties(poresph_petsc PROPERTIES EXPORT_NAME petsc)
target_include_directories(poresph_petsc
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_link_libraries(poresph_petsc
  PUBLIC poresph_solver
  PRIVATE PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
install(TARGETS poresph_petsc
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
