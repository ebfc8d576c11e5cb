# The `poresph` Python module (pybind11): a thin layer over the libraries, as the CLIs are.
# PORESPH_WITH_PYTHON: AUTO builds it when pybind11 and NumPy are found, ON requires them, OFF
# skips it. Built into <build>/python (PYTHONPATH=build/python), installed into
# PORESPH_PYTHON_INSTALL_DIR under the prefix.
if(PORESPH_WITH_PYTHON STREQUAL "OFF")
  message(STATUS "poresph Python module: off (PORESPH_WITH_PYTHON=OFF)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and pybind11 these are
endif()
if(PORESPH_WITH_PYTHON STREQUAL "ON")
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG REQUIRED)
else()
  find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "poresph Python module: not built (needs python3-dev, python3-numpy and pybind11-dev; "
                   "tools/install-deps.sh installs them); its tests are skipped")
    return()
  endif()
endif()

set(PORESPH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for (tests/python)")
pybind11_add_module(poresph_python poresph_module.cpp)
set_target_properties(poresph_python PROPERTIES OUTPUT_NAME poresph
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(poresph_python PRIVATE poresph_mkmedium_build poresph_sphdiff_run)

set(PORESPH_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
# The installed module finds the installed poresph libraries from wherever the prefix is.
file(RELATIVE_PATH module_to_libdir /${PORESPH_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(poresph_python PROPERTIES INSTALL_RPATH "$ORIGIN/${module_to_libdir}")
install(TARGETS poresph_python LIBRARY DESTINATION ${PORESPH_PYTHON_INSTALL_DIR})
message(STATUS "poresph Python module: built into ${PROJECT_BINARY_DIR}/python (${Python3_EXECUTABLE} "
               "${Python3_VERSION}), installed into <prefix>/${PORESPH_PYTHON_INSTALL_DIR}")
