granval_unit_test(test_study test_process.cpp)
target_link_libraries(test_study PRIVATE granval::study)
target_include_directories(test_study PRIVATE ${PROJECT_SOURCE_DIR}/tests/compare)
