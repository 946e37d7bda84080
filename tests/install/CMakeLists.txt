# The installed tree: `cmake --install` into a fresh prefix, then examples/consumer configured,
# built and run against it (find_package(rheoband CONFIG), the engine and the solver).
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/examples/consumer)
set_tests_properties(install_consumer PROPERTIES LABELS unit TIMEOUT 300)
