# The Python module's pytest suites, one ctest entry per file. Without the module (PORESPH_WITH_PYTHON
# off or its packages missing) or without pytest the entries are registered and SKIP, saying why.
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
set(skip_reason "")
if(NOT TARGET poresph_python)
  set(skip_reason "the poresph Python module is not built (PORESPH_WITH_PYTHON, pybind11-dev, python3-numpy)")
else()
  execute_process(COMMAND ${PORESPH_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    set(skip_reason "pytest is not installed for ${PORESPH_PYTHON_EXECUTABLE} (python3-pytest)")
    message(STATUS "poresph Python tests: skipped, ${skip_reason}")
  endif()
endif()
foreach(src ${python_tests})
  get_filename_component(name ${src} NAME_WE)
  if(skip_reason)
    add_test(NAME python.${name} COMMAND /bin/sh -c "echo 'skipped: ${skip_reason}'; exit 77")
  else()
    add_test(NAME python.${name}
      COMMAND ${PORESPH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${src})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PORESPH_TOOLS_DIR=${PROJECT_BINARY_DIR}/tools;PYTHONDONTWRITEBYTECODE=1")
  endif()
  set_tests_properties(python.${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
endforeach()

# cmake --install puts the module where the documented PYTHONPATH finds it, and it runs from there.
if(TARGET poresph_python)
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
  add_test(NAME python.installed_module_imports
    COMMAND bash -euc "rm -rf '${prefix}'
        '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${prefix}' >/dev/null
        cd /
        PYTHONPATH='${prefix}/${PORESPH_PYTHON_INSTALL_DIR}' '${PORESPH_PYTHON_EXECUTABLE}' -c \"
import numpy, poresph
assert poresph.__file__.startswith('${prefix}/'), poresph.__file__
r = poresph.tortuosity(numpy.ones((6, 6, 8), dtype=bool), 1e-4)
assert abs(r['tau'] - 1) < 1e-8, r['tau']
print('installed', poresph.__file__, 'tau', r['tau'])\"")
  set_tests_properties(python.installed_module_imports PROPERTIES LABELS "python;install" TIMEOUT 600)
endif()
