// Fuzz harness: the case-file parser and everything simulate checks before a run starts (schema, resolved
// case, the run's estimate and its limits).
#include "fuzz_harness.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/sph/io/case.hpp"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const granval::config::Config cfg =
            granval::config::parse(granval::sph::case_schema(), text, "fuzz.toml");
        (void)cfg.to_toml();
        const granval::sph::CaseSpec spec = granval::sph::resolve_case(cfg);
        const granval::sph::RunEstimate estimate = granval::sph::estimate_run(spec);
        (void)granval::sph::describe_estimate(estimate);
        granval::sph::check_run_limits(estimate, spec, "fuzz.toml");
    } catch (const granval::Error&) {
    }
    return 0;
}
