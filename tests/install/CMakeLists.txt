# The installed CMake package, used by a ten-line consumer project (tests/install/consumer).
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES LABELS regression TIMEOUT 300)
