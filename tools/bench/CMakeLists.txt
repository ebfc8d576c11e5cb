# Benchmarks: `bench` times the SPH operator and full transient runs (docs/PERFORMANCE.md);
# bench_pack (pack.cmake) times the DEM packing.
if(PORESPH_BUILD_BENCHMARKS)
add_executable(poresph_bench bench.cpp bench_common.cpp bench_heun.cpp bench_image.cpp bench_linear.cpp)
set_target_properties(poresph_bench PROPERTIES OUTPUT_NAME bench)
# bench.cpp times the operator directly through the solver's internal stepper interface.
target_include_directories(poresph_bench PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
target_link_libraries(poresph_bench PRIVATE poresph::solver poresph_cli GSL::gsl OpenMP::OpenMP_CXX)
if(PORESPH_WITH_PETSC)  # bench_petsc: the PETSc engine under mpirun
  add_executable(bench_petsc bench_petsc.cpp bench_common.cpp)
  target_include_directories(bench_petsc PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
  target_link_libraries(bench_petsc PRIVATE poresph::petsc poresph_cli GSL::gsl MPI::MPI_CXX)
endif()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pack.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/pack.cmake)
endif()
