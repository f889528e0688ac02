granval_unit_test(test_core test_profile_series.cpp test_collapse.cpp test_schema.cpp test_atomic_file.cpp test_json_hash.cpp test_cpu_load.cpp)
target_link_libraries(test_core PRIVATE granval::core)
