# The PETSc engine: the library against the built-in solver under mpirun -np 1 and -np 2, and
# sphdiff --engine petsc end to end (a build without PETSc checks that it refuses the engine).
find_program(PORESPH_MPIEXEC NAMES mpirun mpiexec)
if(NOT PORESPH_MPIEXEC)
  set(PORESPH_MPIEXEC "")
endif()
# Open MPI refuses root unless told; oversubscribe so that -np 2 runs on a one-core runner too.
set(poresph_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    OMP_NUM_THREADS=1)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

if(TARGET sphdiff)
  add_executable(test_sphdiff_engine test_sphdiff_engine.cpp)
  target_link_libraries(test_sphdiff_engine PRIVATE poresph::solver OpenVDB::openvdb nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_sphdiff_engine PRIVATE
    SPHDIFF_EXE="$<TARGET_FILE:sphdiff>" MPIEXEC="${PORESPH_MPIEXEC}"
    PORESPH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    $<$<BOOL:${PORESPH_WITH_PETSC}>:PORESPH_WITH_PETSC>)
  add_dependencies(test_sphdiff_engine sphdiff)
  gtest_discover_tests(test_sphdiff_engine DISCOVERY_TIMEOUT 60 PROPERTIES LABELS petsc)
endif()

if(NOT PORESPH_WITH_PETSC)
  foreach(name petsc_engine petsc_box_steady petsc_box_tensor)
    add_test(NAME ${name} COMMAND sh -c "echo 'PETSc engine not built (-DPORESPH_WITH_PETSC=ON)'; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS petsc)
  endforeach()
  return()
endif()
# A gtest program of the library under mpirun -np 1 and -np 2.
function(poresph_petsc_mpi_test name)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE poresph::petsc PkgConfig::PETSC MPI::MPI_CXX GTest::gtest)
  target_compile_definitions(test_${name} PRIVATE PORESPH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  foreach(np 1 2)
    add_test(NAME ${name}_np${np} COMMAND ${PORESPH_MPIEXEC} -np ${np} $<TARGET_FILE:test_${name}>)
    set_tests_properties(${name}_np${np} PROPERTIES ENVIRONMENT "${poresph_mpi_env}" LABELS petsc TIMEOUT 300)
  endforeach()
endfunction()
poresph_petsc_mpi_test(petsc_engine)
poresph_petsc_mpi_test(petsc_box_steady)
poresph_petsc_mpi_test(petsc_box_tensor)
