granval_unit_test(test_compare test_metrics.cpp test_align.cpp test_uncertainty.cpp test_report.cpp)
target_link_libraries(test_compare PRIVATE granval::compare)
target_compile_definitions(test_compare PRIVATE GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A synthetic profile-series writer for the regression test (and bad files on purpose).
add_executable(make_profiles make_profiles.cpp)
target_link_libraries(make_profiles PRIVATE granval::core granval_warnings)

add_test(NAME compare_regression
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression_compare.sh $<TARGET_FILE:granval> $<TARGET_FILE:make_profiles>
          ${CMAKE_CURRENT_BINARY_DIR}/regression)
set_tests_properties(compare_regression PROPERTIES LABELS regression TIMEOUT 120)

add_test(NAME validate_sweep_regression
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression_validate.sh $<TARGET_FILE:granval> $<TARGET_FILE:make_profiles>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/regression-validate)
set_tests_properties(validate_sweep_regression PROPERTIES LABELS regression TIMEOUT 300)

# The default job (`granval validate` with no argument, the README's first command) passes its own
# tolerances and says in its report what the verdict measures. About 90 s on two free cores (simulate at
# dx = 4 mm, then extract); the timeout leaves room for a shared machine, where it took over 600 s.
add_test(NAME default_job_regression
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression_default_job.sh $<TARGET_FILE:granval> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/regression-default-job)
set_tests_properties(default_job_regression PROPERTIES LABELS regression TIMEOUT 900)
