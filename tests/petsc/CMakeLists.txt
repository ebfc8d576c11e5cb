# The PETSc engine against the built-in solver, under mpirun -np 1 and -np 2 (PORESPH_WITH_PETSC).
if(NOT PORESPH_WITH_PETSC)
  add_test(NAME petsc_engine COMMAND sh -c "echo 'PETSc engine not built (-DPORESPH_WITH_PETSC=ON)'; exit 77")
  set_tests_properties(petsc_engine PROPERTIES SKIP_RETURN_CODE 77 LABELS petsc)
  return()
endif()
add_executable(test_petsc_engine test_petsc_engine.cpp)
target_link_libraries(test_petsc_engine PRIVATE poresph::petsc PkgConfig::PETSC MPI::MPI_CXX GTest::gtest)
# Open MPI refuses root unless told; oversubscribe so that -np 2 runs on a one-core runner too.
set(poresph_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    OMP_NUM_THREADS=1)
foreach(np 1 2)
  add_test(NAME petsc_engine_np${np}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:test_petsc_engine>)
  set_tests_properties(petsc_engine_np${np} PROPERTIES ENVIRONMENT "${poresph_mpi_env}" LABELS petsc TIMEOUT 300)
endforeach()
