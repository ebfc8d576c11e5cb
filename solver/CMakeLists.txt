# poresph::solver: SPH diffusion, profiles, the tau fit, the steady estimate. Links the medium
# contract, never geom or CGAL. Sources are grouped by role (src/README.md).
file(GLOB_RECURSE solver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(poresph_solver ${solver_sources})
add_library(poresph::solver ALIAS poresph_solver)
set_target_properties(poresph_solver PROPERTIES EXPORT_NAME solver)
target_include_directories(poresph_solver
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(poresph_solver
  PUBLIC poresph_medium
  PRIVATE Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX)

install(TARGETS poresph_solver EXPORT poresphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/poresph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The lattice sweeps and the multigrid's smoothing loops end in a select (0 off the dynamic sites,
# a guarded reciprocal); under the default -ftrapping-math GCC keeps such loops scalar on AVX2, as
# the lanes a select discards could raise floating-point exceptions. No code here reads the
# exception flags, and the flag changes no computed value (the tests compare to the last bit).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/discretisation/lattice_operator.cpp src/linear/multigrid.cpp
    PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
