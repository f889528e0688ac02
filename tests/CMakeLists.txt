include(GoogleTest)

# One GoogleTest executable per library; each test carries a ctest label (unit, regression, validation).
function(granval_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main granval_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(sph)
add_subdirectory(regression)
add_subdirectory(validation)
add_subdirectory(sph_models)
add_subdirectory(vision)
add_subdirectory(compare)
add_subdirectory(docs)
