# Fuzz harnesses (docs/install.md, "Sanitizers and fuzzing"). Each harness defines LLVMFuzzerTestOneInput.
# With GRANVAL_LIBFUZZER=ON (clang; configure the whole tree with -fsanitize=fuzzer-no-link for coverage) each
# links libFuzzer; otherwise the bounded mutation driver (mutation_driver.cpp), so every build can run them.
option(GRANVAL_LIBFUZZER "Link the fuzz harnesses with libFuzzer (clang -fsanitize=fuzzer)" OFF)

set(granval_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(granval_fuzz_findings ${CMAKE_CURRENT_SOURCE_DIR}/findings)

function(granval_fuzz_harness name)
  if(GRANVAL_LIBFUZZER)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp mutation_driver.cpp)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} granval_warnings)
  if(NOT GRANVAL_LIBFUZZER)
    # A short bounded run from the committed seeds (validation tier: it takes seconds, not a CI check).
    add_test(NAME fuzz_${name}_short
             COMMAND fuzz_${name} --corpus ${granval_fuzz_corpus}/${name} --runs 1000000 --seconds 6 --seed 1
                     --crash-dir ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fuzz_${name}_short PROPERTIES LABELS validation TIMEOUT 120)
    # The seeds and every input that once was a finding, replayed once (regression tier, milliseconds).
    file(GLOB replay CONFIGURE_DEPENDS ${granval_fuzz_corpus}/${name}/* ${granval_fuzz_findings}/${name}/*)
    add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name} ${replay})
    set_tests_properties(fuzz_${name}_replay PROPERTIES LABELS regression TIMEOUT 120)
  endif()
endfunction()

granval_fuzz_harness(case granval::sph)
granval_fuzz_harness(calibration granval::vision)
granval_fuzz_harness(profile_series granval::core)
granval_fuzz_harness(set granval::sph granval::vision)
