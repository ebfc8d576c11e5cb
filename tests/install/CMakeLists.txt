# cmake --install, then an outside project finds poresph with find_package and links the solver.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME install.find_package_consumer
  COMMAND bash -euc "rm -rf '${prefix}' '${consumer_build}'
      '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${prefix}' >/dev/null
      '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${consumer_build}' -DCMAKE_PREFIX_PATH='${prefix}' >/dev/null
      '${CMAKE_COMMAND}' --build '${consumer_build}' >/dev/null
      '${consumer_build}/consumer'")
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 600)
