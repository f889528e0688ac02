# Longer runs against experimental data (ctest label: validation), run by scripts/validate.sh, not in CI.
add_executable(test_validation_water test_water_validation.cpp)
target_include_directories(test_validation_water PRIVATE ${PROJECT_SOURCE_DIR}/tests/regression)
target_link_libraries(test_validation_water PRIVATE GTest::gtest_main granval::core granval_warnings)
target_compile_definitions(test_validation_water PRIVATE
  GRANVAL_EXE="$<TARGET_FILE:granval>" GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_validation_water granval)
gtest_discover_tests(test_validation_water PROPERTIES LABELS validation TIMEOUT 3600 DISCOVERY_TIMEOUT 60)
add_executable(test_validation_dry test_dry_validation.cpp)
target_include_directories(test_validation_dry PRIVATE ${PROJECT_SOURCE_DIR}/tests/regression)
target_link_libraries(test_validation_dry PRIVATE GTest::gtest_main granval::core granval_warnings)
target_compile_definitions(test_validation_dry PRIVATE
  GRANVAL_EXE="$<TARGET_FILE:granval>" GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_validation_dry granval)
gtest_discover_tests(test_validation_dry PROPERTIES LABELS validation TIMEOUT 7200 DISCOVERY_TIMEOUT 60)
add_executable(test_validation_two_fluid test_two_fluid_validation.cpp)
target_include_directories(test_validation_two_fluid PRIVATE ${PROJECT_SOURCE_DIR}/tests/regression)
target_link_libraries(test_validation_two_fluid PRIVATE GTest::gtest_main granval::core granval_warnings)
target_compile_definitions(test_validation_two_fluid PRIVATE
  GRANVAL_EXE="$<TARGET_FILE:granval>" GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_validation_two_fluid granval)
gtest_discover_tests(test_validation_two_fluid PROPERTIES LABELS validation TIMEOUT 7200 DISCOVERY_TIMEOUT 60)
