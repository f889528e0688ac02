// Fuzz harness: the CAL.toml parser (schema, point sets, the map's checks) and the checks against a frame.
#include "fuzz_harness.hpp"
#include "granval/core/error.hpp"
#include "granval/vision/calibration.hpp"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const granval::vision::Calibration cal = granval::vision::parse_calibration(text, "fuzz CAL.toml");
        cal.check_frame_size({640, 400}, "fuzz clip", [](const std::string&) {});
        cal.check_against_frame({640, 400});
        (void)cal.pixel_size_at({cal.gate_x, 0.0});
    } catch (const granval::Error&) {
    }
    return 0;
}
