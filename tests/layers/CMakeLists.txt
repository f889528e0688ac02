# libsph's headers include only the layers below their own (docs/install.md); the second test plants one
# violation at a time to show the check can fail.
set(granval_sph_include ${PROJECT_SOURCE_DIR}/libsph/include)
add_test(NAME layers.libsph_includes_follow_the_layers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${granval_sph_include})
add_test(NAME layers.check_catches_planted_violations
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_selftest.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh
                 ${granval_sph_include} ${CMAKE_CURRENT_BINARY_DIR}/selftest)
set_tests_properties(layers.libsph_includes_follow_the_layers layers.check_catches_planted_violations
                     PROPERTIES LABELS unit TIMEOUT 60)
