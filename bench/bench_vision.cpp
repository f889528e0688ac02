// bench_vision: extraction speed against the raw decode rate of the same file, at the paper's frame size.
//   bench_vision render DIR [frames] [codec]   renders a 1696 x 1710 clip of the analytic dry collapse into
//   DIR bench_vision run DIR [ratio|gmm|forest] [overlay]
//                                               decodes it (raw rate), extracts it with that segmentation
//                                               (the learned ones for 4 mm beads, about 25 px here, and the
//                                               column height of the clip), optionally writing the QA
//                                               overlay as well, and prints the rates and peak memory
// Run the two steps as separate processes so that the peak memory is the extraction's alone; pin to two
// cores (taskset -c 0,1) to measure "on 2 cores". scripts/bench-vision.sh does both.
#include "granval/core/error.hpp"
#include "granval/vision/analytic_collapse.hpp"
#include "granval/vision/calibration.hpp"
#include "granval/vision/extractor.hpp"
#include "granval/vision/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <sys/resource.h>
#include <vector>

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double peak_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

std::filesystem::path find_video(const std::filesystem::path& dir) {
    for (const char* name : {"bench.mp4", "bench.avi"})
        if (std::filesystem::exists(dir / name)) return dir / name;
    throw granval::Error("bench: no bench.mp4 or bench.avi in '" + dir.string() +
                         "'; run 'bench_vision render' first");
}

} // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (argc < 3 || (mode != "render" && mode != "run")) {
            std::cerr << "usage: bench_vision render DIR [frames] [mjpg|h264] | bench_vision run DIR "
                         "[ratio|gmm|forest] [overlay]\n";
            return 2;
        }
        const std::filesystem::path dir = argv[2];
        if (mode == "render") {
            granval::vision::RenderOptions o;
            o.width = 1696;
            o.height = 1710;
            o.fps = 500;
            o.noise = 2.0;
            o.blur = 1.0;
            o.name = "bench";
            o.codec = argc > 4 ? argv[4] : "h264";
            const int frames = argc > 3 ? std::stoi(argv[3]) : 300;
            o.duration = (frames - o.still_frames) / o.fps;
            const auto series = granval::vision::AnalyticCollapse::preset("dry").series();
            const double t = now();
            const auto r = granval::vision::render_footage(series, o, dir);
            std::cout << "rendered " << r.frames << " frames of 1696 x 1710 in " << now() - t << " s -> "
                      << r.video << "\n";
            return 0;
        }
        const std::filesystem::path video = find_video(dir);
        cv::setNumThreads(2);
        const std::string method = argc > 3 ? argv[3] : "ratio";
        const bool overlay = argc > 4 && std::string(argv[4]) == "overlay";
        std::vector<std::string> overrides{"segmentation.method=\"" + method + "\""};
        if (method != "ratio")
            overrides.insert(overrides.end(), {"tank.grain_diameter=0.004", "tank.column_height=0.08",
                                               "segmentation.background_frames=2"});
        const auto cal = granval::vision::load_calibration(dir / "CAL.toml", overrides);
        // Decode and extraction alternate, three times each, and the medians are reported: the machine is
        // shared, so single runs vary by tens of per cent.
        std::vector<double> decode, extract;
        long frames = 0;
        std::size_t columns = 0;
        for (int rep = 0; rep < 3; ++rep) {
            double t = now();
            frames = 0;
            {
                cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
                cv::Mat f;
                while (cap.read(f))
                    ++frames; // raw decode rate: reading every frame, nothing else
            }
            decode.push_back(static_cast<double>(frames) / (now() - t));
            granval::vision::ExtractOptions opt;
            opt.video = video;
            if (overlay) opt.overlay = dir / "bench_qa.avi";
            t = now();
            const auto res = granval::vision::extract_profiles(cal, opt);
            extract.push_back(static_cast<double>(res.frames_read) / (now() - t));
            columns = res.series.nx();
        }
        const auto median = [](std::vector<double> v) {
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        std::cout << "video " << video.string() << " (" << frames << " frames, " << columns << " columns), "
                  << "segmentation " << method << (overlay ? ", with the QA overlay" : "") << "\n"
                  << "raw decode:  " << median(decode) << " fps (runs";
        for (double d : decode)
            std::cout << " " << d;
        std::cout << ")\nextraction:  " << median(extract) << " fps (runs";
        for (double e : extract)
            std::cout << " " << e;
        std::cout << ")\nratio:       " << median(extract) / median(decode) << " of the decode rate\n"
                  << "peak memory: " << peak_mib() << " MiB (resident, whole process)\n";
    } catch (const granval::Error& e) {
        std::cerr << "bench_vision: error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
