// Fuzz harness: `--set section.key=value` overrides, one per input line, applied to a valid case file
// (first byte even) or a valid CAL.toml (odd), as simulate and extract apply them.
#include "fuzz_harness.hpp"
#include "granval/core/error.hpp"
#include "granval/core/schema.hpp"
#include "granval/sph/io/case.hpp"
#include "granval/vision/calibration.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* kCase = R"([case]
name = "fuzz"
[tank]
length = 0.3
height = 0.1
[soil]
column_length = 0.06
column_height = 0.08
density = 2500.0
initial_solid_fraction = 0.57
youngs_modulus = 150e6
poisson_ratio = 0.3
friction_angle = 25.0
[sph]
dx = 0.004
[time]
end = 0.05
[output]
interval = 0.01
)";

constexpr const char* kCalibration = R"([calibration]
method = "scale"
[scale]
ruler = [[0, 390], [600, 390]]
spacing = 0.3
floor = [[0, 390], [600, 390]]
[roi]
x_min = 0.0
x_max = 0.3
y_max = 0.1
[tank]
gate_x = 0.06
[video]
fps = 100
)";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const bool calibration = (data[0] & 1) != 0;
    std::vector<std::string> sets;
    std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    for (std::string line; std::getline(in, line);)
        sets.push_back(line);
    try {
        if (calibration) {
            (void)granval::vision::parse_calibration(kCalibration, "fuzz CAL.toml", sets);
        } else {
            const granval::config::Config cfg =
                granval::config::parse(granval::sph::case_schema(), kCase, "fuzz.toml", sets);
            const granval::sph::CaseSpec spec = granval::sph::resolve_case(cfg);
            granval::sph::check_run_limits(granval::sph::estimate_run(spec), spec, "fuzz.toml");
        }
    } catch (const granval::Error&) {
    }
    return 0;
}
