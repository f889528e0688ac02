# Small cases through the real executable (ctest label: regression).
add_executable(test_regression_simulate test_simulate_cli.cpp test_reliability_cli.cpp test_dry_collapse_cli.cpp test_two_fluid_cli.cpp test_profile_cli.cpp cli_helpers.hpp martin_moyce.hpp)
target_link_libraries(test_regression_simulate PRIVATE GTest::gtest_main granval::core granval_warnings)
target_compile_definitions(test_regression_simulate PRIVATE
  GRANVAL_EXE="$<TARGET_FILE:granval>" GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_regression_simulate granval)
gtest_discover_tests(test_regression_simulate PROPERTIES LABELS regression DISCOVERY_TIMEOUT 60)

# The reliability trials (scripts/torture.sh): bad and extreme inputs with their expected exit code, message
# and files afterwards; the cheap part, under a minute.
add_test(NAME torture_cheap COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/torture.sh $<TARGET_FILE:granval>)
set_tests_properties(torture_cheap PROPERTIES LABELS regression TIMEOUT 300)
