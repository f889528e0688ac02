// vision_accuracy TRUTH.h5 EXTRACTED.h5 [max_surface_rmse_px max_front_rmse_px max_t0_frames]
// Prints the accuracy of an extraction against the truth of synthetic footage; with limits, exits 1 when
// one is exceeded (the regression tests and scripts/validate-vision.sh use it).
#include "granval/core/error.hpp"
#include "granval/core/profile_series.hpp"
#include "granval/vision/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
    if (argc != 3 && argc != 6) {
        std::cerr << "usage: vision_accuracy TRUTH.h5 EXTRACTED.h5 [max_surface_rmse_px max_front_rmse_px "
                     "max_t0_frames]\n";
        return 2;
    }
    try {
        const auto truth = granval::read_profile_series(argv[1]);
        const auto extracted = granval::read_profile_series(argv[2]);
        const auto a = granval::vision::measure_accuracy(truth, extracted);
        std::cout << a.summary() << "\n";
        if (std::getenv("VISION_ACCURACY_FRAMES"))
            for (std::size_t k = 0; k < a.front_error_px.size(); ++k)
                std::cout << "frame " << k << " front_error_px " << a.front_error_px[k] << " surface_rmse_px "
                          << a.surface_rmse_frame_px[k] << "\n";
        if (const char* dump = std::getenv("VISION_ACCURACY_DUMP")) { // x, truth, extracted of one frame
            const auto k = static_cast<std::size_t>(std::stoul(dump));
            const double fps = std::stod(truth.provenance.at("fps"));
            const auto frame = std::lround((extracted.t.at(k) + extracted.t0) * fps);
            for (std::size_t it = 0; it < truth.nt(); ++it)
                if (std::lround((truth.t[it] + truth.t0) * fps) == frame)
                    for (std::size_t i = 0; i < extracted.nx(); ++i) {
                        const double x = extracted.x[i];
                        const auto j = static_cast<std::size_t>(
                            std::lower_bound(truth.x.begin(), truth.x.end(), x) - truth.x.begin());
                        if (j >= truth.nx()) break;
                        std::cout << x << " " << truth.h_at(it, j) << " " << extracted.h_at(k, i) << "\n";
                    }
        }
        if (argc == 6) {
            const double ms = std::stod(argv[3]), mf = std::stod(argv[4]), mt = std::stod(argv[5]);
            bool ok = true;
            if (!(a.surface_rmse_px <= ms))
                std::cout << "FAIL surface RMSE " << a.surface_rmse_px << " px > " << ms << "\n", ok = false;
            if (!(a.front_rmse_px <= mf))
                std::cout << "FAIL front RMSE " << a.front_rmse_px << " px > " << mf << "\n", ok = false;
            if (!(a.t0_error_frames <= mt))
                std::cout << "FAIL t0 error " << a.t0_error_frames << " frames > " << mt << "\n", ok = false;
            // Missing samples beyond 2 % mean the extraction lost the surface somewhere.
            const double missing = static_cast<double>(a.missing_samples) /
                                   static_cast<double>(a.missing_samples + a.surface_samples);
            if (missing > 0.02)
                std::cout << "FAIL missing samples " << missing * 100 << " % > 2 %\n", ok = false;
            return ok ? 0 : 1;
        }
    } catch (const granval::Error& e) {
        std::cerr << "vision_accuracy: error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
