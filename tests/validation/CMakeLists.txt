# Longer runs against experimental data (ctest label: validation), run by scripts/validate.sh, not in CI.
# Each runs the granval executable (the regression tier's cli_helpers.hpp).
function(granval_validation_test name source timeout)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/regression)
  target_link_libraries(${name} PRIVATE GTest::gtest_main granval::core granval_warnings)
  target_compile_definitions(${name} PRIVATE
    GRANVAL_EXE="$<TARGET_FILE:granval>" GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} granval)
  gtest_discover_tests(${name} PROPERTIES LABELS validation TIMEOUT ${timeout} DISCOVERY_TIMEOUT 60)
endfunction()

granval_validation_test(test_validation_water test_water_validation.cpp 3600)
granval_validation_test(test_validation_dry test_dry_validation.cpp 7200)
granval_validation_test(test_validation_two_fluid test_two_fluid_validation.cpp 7200)
