#pragma once
// Fuzz harnesses share libFuzzer's entry point, LLVMFuzzerTestOneInput: built with clang and
// -fsanitize=fuzzer (GRANVAL_LIBFUZZER=ON) they run under libFuzzer, otherwise under the bounded mutation
// driver of mutation_driver.cpp. A harness returns normally for accepted input and for input refused with
// granval::Error (a named, user-facing refusal); any other exception or a crash is a finding.
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
